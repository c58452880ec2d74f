// SPDX-License-Identifier: MIT
/// @file
/// @brief The live system's CPU beside the rig's, per process: `director serve` (the rig, body
///        model and Body Model Server on the emulated thesis rig), `director live` (the same plus
///        the BMS client session, the master controller, the creatures at 60 Hz and the viewer
///        server), and `director live --bee tcp:` with its `director bee` process, each running
///        the thesis 1.3 motion for the same wall time. CPU is each process's own user + system
///        time (wait4's rusage), over its whole run.
///
///   bench_live_cpu [--seconds S]      (S of wall clock per configuration, default 20)
///
/// Prints one line per process: configuration, process, CPU seconds, CPU % of one core,
/// and the ratio of each to `director serve`'s. Figures: docs/performance.md § "Live system".
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace {

const std::string kScenarios = DIRECTOR_SOURCE_DIR "/scenarios/";

struct Child {
  pid_t pid = -1;
  int out = -1;  ///< its stdout (a pipe)
};

Child spawn(const std::vector<std::string>& args) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    std::vector<std::string> copy = args;
    std::vector<char*> argv;
    std::string bin = DIRECTOR_BINARY;
    argv.push_back(bin.data());
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  close(fds[1]);
  return {pid, fds[0]};
}

/// The first stdout line starting with `prefix` (blocking; the child prints it at start).
std::optional<std::string> lineStarting(const Child& c, const std::string& prefix) {
  std::string line;
  char ch = 0;
  while (read(c.out, &ch, 1) == 1) {
    if (ch != '\n') {
      line += ch;
      continue;
    }
    if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
    line.clear();
  }
  return std::nullopt;
}

/// Drains a child's stdout on a thread so that it never blocks on a full pipe.
std::thread drain(int fd) {
  return std::thread([fd] {
    char buffer[4096];
    while (read(fd, buffer, sizeof buffer) > 0) {
    }
    close(fd);
  });
}

/// SIGINT, then its CPU seconds (user + system) from wait4.
double stopAndMeasure(Child& c) {
  kill(c.pid, SIGINT);
  int status = 0;
  rusage usage{};
  wait4(c.pid, &status, 0, &usage);
  const auto s = [](const timeval& t) { return t.tv_sec + t.tv_usec / 1e6; };
  return s(usage.ru_utime) + s(usage.ru_stime);
}

struct Row {
  std::string configuration, process;
  double cpu = 0, wall = 0;
};

std::vector<std::string> liveArgs() {
  return {"live",
          "--rig",
          kScenarios + "rig-thesis.yaml",
          "--emulate",
          "--motion",
          kScenarios + "motion/thesis-1.3.yaml",
          "--transcript",
          kScenarios + "bee/thesis-1.3.transcript",
          "--listen",
          "127.0.0.1:0",
          "--view",
          "127.0.0.1:0"};
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 20.0;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::atof(argv[++i]);
  const auto wait = std::chrono::duration<double>(seconds);
  std::vector<Row> rows;

  const auto run = [&](const std::string& name, std::vector<std::string> args, bool withBee) {
    Child bee;
    std::thread beeDrain;
    if (withBee) {
      bee = spawn({"bee", "--listen", "127.0.0.1:0"});
      const auto address = lineStarting(bee, "listening ");
      if (!address) {
        std::fprintf(stderr, "bench_live_cpu: director bee did not start\n");
        return false;
      }
      args.push_back("--bee");
      args.push_back("tcp:" + *address);
      beeDrain = drain(bee.out);
    }
    const auto t0 = std::chrono::steady_clock::now();
    Child c = spawn(args);
    std::thread d = drain(c.out);
    std::this_thread::sleep_for(wait);  // the measured run: wall time, not synchronisation
    const double cpu = stopAndMeasure(c);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    d.join();
    rows.push_back({name, args[0], cpu, wall});
    if (withBee) {
      rows.push_back({name, "bee", stopAndMeasure(bee), wall});
      beeDrain.join();
    }
    return true;
  };

  if (!run("rig",
           {"serve", "--rig", kScenarios + "rig-thesis.yaml", "--emulate", "--motion",
            kScenarios + "motion/thesis-1.3.yaml", "--listen", "127.0.0.1:0", "--status", "0"},
           false) ||
      !run("live", liveArgs(), false) || !run("live, bee process", liveArgs(), true))
    return 1;

  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  std::printf("bench_live_cpu: %.0f s per configuration; load average %.2f %.2f %.2f\n", seconds,
              load[0], load[1], load[2]);
  std::printf("%-18s %-7s %9s %9s %12s\n", "configuration", "process", "cpu_s", "cpu_%",
              "x_rig_serve");
  const double rig = rows.front().cpu / rows.front().wall;
  for (const Row& r : rows) {
    const double share = r.cpu / r.wall;
    std::printf("%-18s %-7s %9.2f %9.1f %12.2f\n", r.configuration.c_str(), r.process.c_str(),
                r.cpu, 100.0 * share, rig > 0 ? share / rig : 0.0);
  }
  return 0;
}

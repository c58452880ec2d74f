// SPDX-License-Identifier: MIT
/// @file
/// @brief `director bench`: run scenario files (docs/scenarios.md) in real or virtual time, judge
///        them, write report.json, junit.xml and index.html.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/director/commands.hpp"
#include "io/file.hpp"
#include "scenario/report.hpp"
#include "scenario/runner.hpp"

namespace director::app {
namespace {

namespace fs = std::filesystem;

struct BenchOptions {
  std::vector<std::string> scenarios;
  bool realtime = false;
  bool virtualTime = false;
  std::string report;
  std::optional<std::uint64_t> seed;
  std::string againstRig;
  std::string golden;
  bool updateGolden = false;
  bool quiet = false;
};

// scenarios/default.yaml from the working directory, else from the source
// tree the program was built in (build/bin/director → ../../scenarios).
fs::path defaultScenario() {
  const fs::path here = "scenarios/default.yaml";
  if (fs::exists(here)) return here;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path p = exe.parent_path().parent_path().parent_path() / "scenarios/default.yaml";
    if (fs::exists(p)) return p;
  }
  return here;
}

int runOne(const BenchOptions& o, const fs::path& file, bool many) {
  scenario::LoadedScenario loaded;
  if (const Status s = scenario::loadScenario(file, &loaded); !s) {
    std::cerr << "director bench: " << s.reason() << "\n";
    return kExitUsage;
  }
  scenario::RunOptions ro;
  ro.mode = o.virtualTime ? scenario::RunMode::Virtual : scenario::RunMode::Realtime;
  if (!o.againstRig.empty()) {
    if (const Status s = scenario::replaceRig(o.againstRig, &loaded); !s) {
      std::cerr << "director bench: " << s.reason() << "\n";
      return kExitUsage;
    }
    ro.mode = scenario::RunMode::AgainstRig;
  }
  ro.seed = o.seed;
  const bool tty = isatty(STDERR_FILENO) != 0;
  double lastPrinted = -1e9;
  if (!o.quiet)
    ro.progress = [&](const scenario::RunResult& partial, double elapsed) {
      // On a terminal the line is rewritten in place; in a log, every 10 s.
      if (tty) {
        std::cerr << "\r" << scenario::progressLine(partial, elapsed) << "\033[K" << std::flush;
      } else if (elapsed - lastPrinted >= 10.0 || elapsed >= partial.durationSeconds) {
        std::cerr << scenario::progressLine(partial, elapsed) << "\n";
        lastPrinted = elapsed;
      }
    };
  scenario::RunResult result;
  const Status s = scenario::runScenario(loaded, ro, &result);
  if (tty && !o.quiet) std::cerr << "\n";
  if (!s) {
    std::cerr << "director bench: " << s.reason() << "\n";
    return s.code() == Errc::InvalidArgument ? kExitUsage : kExitCheckFailed;
  }
  const fs::path dir = o.report.empty() ? fs::path("build/reports") / result.scenario
                       : many           ? fs::path(o.report) / result.scenario
                                        : fs::path(o.report);
  std::error_code ec;
  fs::create_directories(dir, ec);
  for (const auto& [name, text] :
       {std::pair<const char*, std::string>{"report.json", scenario::reportJson(result)},
        {"junit.xml", scenario::junitXml(result)},
        {"index.html", scenario::indexHtml(result)}}) {
    if (const Status w = io::writeTextFileAtomic(dir / name, text); !w) {
      std::cerr << "director bench: " << w.reason() << "\n";
      return kExitCheckFailed;
    }
  }
  int exit = result.passed() ? kExitOk : kExitCheckFailed;
  for (const auto& c : result.checks)
    if (!c.pass)
      std::cout << (c.skipped ? "  skip " : "  FAIL ") << c.name << ": expected " << c.expected
                << "; actual " << c.actual << (c.reason.empty() ? "" : " (" + c.reason + ")")
                << "\n";
  std::size_t passed = 0, skipped = 0;
  for (const auto& c : result.checks) {
    passed += c.pass ? 1 : 0;
    skipped += c.skipped ? 1 : 0;
  }
  if (!o.golden.empty()) {
    const fs::path g = fs::path(o.golden) / (result.scenario + ".golden");
    const std::string text = scenario::goldenText(result);
    if (o.updateGolden) {
      fs::create_directories(g.parent_path(), ec);
      if (const Status w = io::writeTextFileAtomic(g, text); !w) {
        std::cerr << "director bench: " << w.reason() << "\n";
        return kExitCheckFailed;
      }
      std::cout << "golden written: " << g.string() << "\n";
    } else {
      Status rs;
      const std::string want = io::readTextFile(g, rs);
      if (!rs || want != text) {
        std::cout << "  FAIL golden " << g.string() << ": "
                  << (rs ? "differs (regenerate with scenarios/update-golden.sh if intended)"
                         : rs.reason())
                  << "\n--- got\n" << text;
        exit = kExitCheckFailed;
      } else {
        std::cout << "golden matches: " << g.string() << "\n";
      }
    }
  }
  std::cout << result.scenario << " (" << result.mode << ", seed " << result.seed << ", "
            << result.durationSeconds << " s): " << passed << " passed, " << result.failures()
            << " failed, " << skipped << " skipped; report in " << dir.string() << "/\n";
  for (const auto& n : result.notes) std::cout << "  note: " << n << "\n";
  return exit;
}

int runBench(const BenchOptions& o) {
  std::vector<fs::path> files(o.scenarios.begin(), o.scenarios.end());
  if (files.empty()) files.push_back(defaultScenario());
  int worst = kExitOk;
  for (const auto& f : files) worst = std::max(worst, runOne(o, f, files.size() > 1));
  return worst;
}

}  // namespace

void registerBenchCommand(CLI::App& root, Action& action) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* bench = root.add_subcommand(
      "bench",
      "Run scenario files (default scenarios/default.yaml): emulators, drivers, body model, "
      "BMS client, segmenter, master controller and bee, judged by the scenario's assertions "
      "(docs/scenarios.md). Exit 0 when every assertion holds, 1 when one fails, 2 on a bad file");
  bench->add_option("scenario", o->scenarios, "Scenario files");
  auto* rt = bench->add_flag("--realtime", o->realtime,
                             "Run against the wall clock over ptys (the default)");
  bench->add_flag("--virtual", o->virtualTime,
                  "Run in virtual time over simulated wires: deterministic, as fast as the CPU allows")
      ->excludes(rt);
  bench->add_option("--report", o->report,
                    "Where to write report.json, junit.xml, index.html (default "
                    "build/reports/<scenario>/; with several scenarios DIR/<scenario>/)");
  bench->add_option("--seed", o->seed, "Override the scenario's seed");
  bench->add_option("--against-rig", o->againstRig,
                    "A rig file of real devices: run the assertions that need no scripted "
                    "subject (rate, loss, latency) on it")
      ->check(CLI::ExistingFile);
  bench->add_option("--golden", o->golden,
                    "Compare the run's golden text (commands, segments, verdicts) with "
                    "DIR/<scenario>.golden; exit 1 on a difference");
  bench->add_flag("--update-golden", o->updateGolden, "With --golden: write the golden files");
  bench->add_flag("-q,--quiet", o->quiet, "No progress line");
  onChosen(bench, action, [o] {
    if (o->updateGolden && o->golden.empty()) {
      std::cerr << "director bench: --update-golden needs --golden DIR\n";
      return kExitUsage;
    }
    if (!o->againstRig.empty() && o->virtualTime) {
      std::cerr << "director bench: --against-rig runs real devices in real time; drop --virtual\n";
      return kExitUsage;
    }
    return runBench(*o);
  });
}

}  // namespace director::app

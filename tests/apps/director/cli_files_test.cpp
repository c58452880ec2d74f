// SPDX-License-Identifier: MIT
/// @file
/// @brief Every command that reads a file, as a careless user runs it: a directory or a missing
///        file names the path and the reason; an oversized or endless file is refused with its
///        limit; a repeated YAML key names the file and both lines; damaged recordings and captures
///        end every reader by one rule (0 read to the end, 1 damaged part way and said so, 2
///        unusable), and text from a capture cannot drive the terminal. Also `director client`
///        against a server that accepts and never answers: exit 1 with the reason.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "core/capture/capture.hpp"
#include "io/capture_file.hpp"
#include "tests/server/recording_support.hpp"
#include "tests/support/director_process.hpp"
#include "tests/support/temp_file.hpp"

namespace director::app {
namespace {

namespace fs = std::filesystem;
using testing::DirectorRun;
using testing::runDirector;

fs::path scratch(const std::string& name) {
  return testing::tempFile("cli-files", name);
}

std::string source(const std::string& relative) {
  return std::string(DIRECTOR_SOURCE_DIR) + "/" + relative;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(CliFiles, ADirectoryNamesItselfInEveryCommand) {
  const fs::path dir = scratch("a-directory");
  fs::create_directories(dir);
  const std::string d = dir.string();
  const std::vector<std::vector<std::string>> commands = {{"serve", "--rig", d, "--emulate"},
                                                          {"body", "rig", d},
                                                          {"motion", "check", d},
                                                          {"bench", d, "--virtual"},
                                                          {"capture", "show", d},
                                                          {"convert", d},
                                                          {"play", d, "--listen", "127.0.0.1:0"},
                                                          {"client", "--file", d}};
  for (const auto& args : commands) {
    const DirectorRun run = runDirector(args);
    EXPECT_EQ(run.exit, 2) << args[0] << ": " << run.err;
    EXPECT_TRUE(contains(run.err, d + " is a directory")) << args[0] << ": " << run.err;
    EXPECT_FALSE(contains(run.err, "basic_filebuf")) << run.err;
  }
}

TEST(CliFiles, AMissingFileNamesThePathAndTheReason) {
  const std::string missing = scratch("no-such-file.yaml").string();
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"body", "rig", missing}, {"convert", missing}, {"capture", "show", missing}}) {
    const DirectorRun run = runDirector(args);
    EXPECT_EQ(run.exit, 2) << run.err;
    EXPECT_TRUE(contains(run.err, missing + ": No such file or directory")) << run.err;
  }
}

TEST(CliFiles, AnOversizedOrEndlessFileIsRefusedWithItsLimit) {
  const fs::path big = scratch("big.yaml");
  {
    std::ofstream out(big);
    const std::string line = "# padding padding padding padding padding padding padding\n";
    for (std::size_t n = 0; n * line.size() < (5U << 20); ++n) out << line;
  }
  DirectorRun run = runDirector({"serve", "--rig", big.string(), "--emulate"});
  EXPECT_EQ(run.exit, 2) << run.err;
  EXPECT_TRUE(contains(run.err, "larger than the 4 MiB this file may have")) << run.err;
  // A device with no end is read to the limit, not until memory runs out.
  run = runDirector({"body", "rig", "/dev/zero"}, std::chrono::seconds(20));
  EXPECT_EQ(run.exit, 2) << run.err;
  EXPECT_TRUE(contains(run.err, "/dev/zero holds more than the 4 MiB this file may have"))
      << run.err;
}

TEST(CliFiles, ARepeatedYamlKeyNamesTheFileAndBothLines) {
  std::ifstream in(source("scenarios/rig-thesis.yaml"));
  std::string rig((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(rig.rfind("name:", 0), std::string::npos);  // the test adds its own first line
  const fs::path path = scratch("repeated.yaml");
  writeText(path, "name: first\n" + rig + "\nname: second\n");
  const DirectorRun run = runDirector({"serve", "--rig", path.string(), "--emulate"});
  EXPECT_EQ(run.exit, 2) << run.err;
  EXPECT_TRUE(contains(run.err, path.string() + ":")) << run.err;
  EXPECT_TRUE(contains(run.err, "name: the key is repeated (first at line 1)")) << run.err;

  const fs::path motion = scratch("repeated-motion.yaml");
  writeText(motion, "duration: 2\nduration: 3\n");
  const DirectorRun m = runDirector({"motion", "check", motion.string()});
  EXPECT_EQ(m.exit, 2) << m.err;
  EXPECT_TRUE(contains(m.err, "line 2, column 1: duration: the key is repeated (first at line 1)"))
      << m.err;
}

/// The recordings of the exit-status rule: whole, torn (a recorder killed
/// mid-entry), damaged in the middle, without its CALIBRATION, not one.
struct Recordings {
  Recordings() {
    const auto ends = testing::writeTestRecording(whole, 40);
    fs::copy_file(whole, torn, fs::copy_options::overwrite_existing);
    fs::resize_file(torn, ends.back() - 7);
    fs::copy_file(whole, damaged, fs::copy_options::overwrite_existing);
    {
      // One payload byte of the 20th DATA entry: its CRC no longer matches.
      std::fstream f(damaged, std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(static_cast<std::streamoff>(ends[19] + 20));
      f.put('\x5A');
    }
    testing::writeTestRecording(noCalibration, 5, false);
    writeText(garbage, "these are not the bytes of a recording\n");
  }
  fs::path whole = scratch("whole.bodydata");
  fs::path torn = scratch("torn.bodydata");
  fs::path damaged = scratch("damaged.bodydata");
  fs::path noCalibration = scratch("nocal.bodydata");
  fs::path garbage = scratch("garbage.bodydata");
};

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(CliFiles, ConvertExitsByTheRule) {
  const Recordings r;
  DirectorRun run = runDirector({"convert", r.whole.string()});
  EXPECT_EQ(run.exit, 0) << run.err;
  EXPECT_EQ(lines(run.out), 41U);  // the header row and 40 records

  run = runDirector({"convert", r.torn.string()});
  EXPECT_EQ(run.exit, 0) << run.err;
  EXPECT_EQ(lines(run.out), 40U);
  EXPECT_TRUE(contains(run.err, "torn tail: the frame at offset")) << run.err;
  EXPECT_TRUE(contains(run.err, "needs")) << run.err;

  run = runDirector({"convert", r.damaged.string()});
  EXPECT_EQ(run.exit, 1) << run.err;
  EXPECT_EQ(lines(run.out), 20U);  // the header row and the 19 records before the damage
  EXPECT_TRUE(contains(run.err, "damaged at offset")) << run.err;
  EXPECT_TRUE(contains(run.err, "the 19 rows before it were converted")) << run.err;

  run = runDirector({"convert", r.noCalibration.string()});
  EXPECT_EQ(run.exit, 2) << run.err;
  EXPECT_EQ(run.out, "");
  EXPECT_TRUE(contains(run.err, "does not start with a CALIBRATION")) << run.err;

  run = runDirector({"convert", r.garbage.string()});
  EXPECT_EQ(run.exit, 2) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST(CliFiles, ClientOnAFileExitsByTheSameRule) {
  const Recordings r;
  const auto client = [](const fs::path& p) {
    return runDirector({"client", "--file", p.string(), "--speed", "max", "--format", "csv",
                        "--parts", "RA,RH", "--rate", "100"});
  };
  DirectorRun run = client(r.whole);
  EXPECT_EQ(run.exit, 0) << run.err;
  EXPECT_EQ(lines(run.out), 41U);
  run = client(r.torn);
  EXPECT_EQ(run.exit, 0) << run.err;
  EXPECT_EQ(lines(run.out), 40U);
  run = client(r.damaged);
  EXPECT_EQ(run.exit, 1) << run.err;
  EXPECT_EQ(lines(run.out), 20U);
  EXPECT_TRUE(contains(run.err, "damaged at offset")) << run.err;
  run = client(r.noCalibration);
  EXPECT_EQ(run.exit, 2) << run.err;
  run = client(r.garbage);
  EXPECT_EQ(run.exit, 2) << run.err;
}

TEST(CliFiles, PlayExitsByTheSameRule) {
  const Recordings r;
  const auto play = [](const fs::path& p) {
    return runDirector({"play", p.string(), "--speed", "max", "--listen", "127.0.0.1:0"});
  };
  EXPECT_EQ(play(r.whole).exit, 0);
  EXPECT_EQ(play(r.torn).exit, 0);
  const DirectorRun damaged = play(r.damaged);
  EXPECT_EQ(damaged.exit, 1) << damaged.err;
  EXPECT_TRUE(contains(damaged.err, "the 19 updates before it were played")) << damaged.err;
  EXPECT_EQ(play(r.noCalibration).exit, 2);
  EXPECT_EQ(play(r.garbage).exit, 2);
}

TEST(CliFiles, CaptureShowEscapesTextAndExitsByTheRule) {
  const fs::path path = scratch("notes.capture");
  {
    Status status;
    auto sink = io::CaptureFileSink::create(path, {{"device", "flock\x1b]0;owned\x07"}}, status);
    ASSERT_TRUE(sink) << status.toString();
    capture::Event note;
    note.kind = capture::EventKind::Note;
    const std::string text = "cursor home \x1b[H and clear \x1b[2J, bell \x07, caf\xc3\xa9";
    note.data.assign(text.begin(), text.end());
    sink->record(note);
    capture::Event bytes;
    bytes.data = {0x4F, 0x01};
    sink->record(bytes);
    ASSERT_TRUE(sink->close());
  }
  DirectorRun run = runDirector({"capture", "show", path.string()});
  EXPECT_EQ(run.exit, 0) << run.err;
  EXPECT_EQ(run.out.find('\x1b'), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find('\x07'), std::string::npos) << run.out;
  EXPECT_TRUE(
      contains(run.out, "-- note: cursor home \\x1B[H and clear \\x1B[2J, bell \\x07, caf\xc3\xa9"))
      << run.out;
  EXPECT_TRUE(contains(run.out, "# device: flock\\x1B]0;owned\\x07")) << run.out;

  // Damaged in the middle: what came before is shown, and the exit says so.
  const fs::path damaged = scratch("damaged.capture");
  fs::copy_file(path, damaged, fs::copy_options::overwrite_existing);
  {
    const auto size = fs::file_size(damaged);
    std::ofstream(damaged, std::ios::app | std::ios::binary)
        .write("\x05\x00\x00\x00zzzzz\x00\x00\x00\x00", 13);
    std::fstream f(damaged, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size - 5));  // inside the last complete event's payload
    f.put('\x00');
  }
  run = runDirector({"capture", "show", damaged.string()});
  EXPECT_EQ(run.exit, 1) << run.err;
  EXPECT_TRUE(contains(run.out, "-- note:")) << run.out;
  EXPECT_TRUE(contains(run.err, "corrupt frame")) << run.err;

  writeText(scratch("garbage.capture"), "not a capture");
  run = runDirector({"capture", "show", scratch("garbage.capture").string()});
  EXPECT_EQ(run.exit, 2) << run.err;
}

// A listener that never accepts: the kernel completes the TCP handshake
// (the backlog), so the client connects and then hears nothing at all.
TEST(CliExits, ClientGivesUpOnAServerThatNeverAnswers) {
  const int mute = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(mute, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  ASSERT_EQ(::bind(mute, reinterpret_cast<sockaddr*>(&address), length), 0);
  ASSERT_EQ(::listen(mute, 4), 0);
  ASSERT_EQ(::getsockname(mute, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const std::string server = "127.0.0.1:" + std::to_string(ntohs(address.sin_port));
  const auto started = std::chrono::steady_clock::now();
  const DirectorRun run = runDirector({"client", "--connect", server, "--handshake-timeout", "0.5"},
                                      std::chrono::seconds(10));
  const auto took = std::chrono::steady_clock::now() - started;
  ::close(mute);
  EXPECT_EQ(run.exit, 1) << run.err;
  EXPECT_TRUE(contains(run.err, "no WELCOME from " + server)) << run.err;
  EXPECT_EQ(run.out, "");
  EXPECT_LT(took, std::chrono::seconds(5));
}

}  // namespace
}  // namespace director::app

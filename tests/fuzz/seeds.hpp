// SPDX-License-Identifier: MIT
/// @file
/// @brief Every fuzz target's seed corpus, taken from the golden vectors
///        the repository already holds, so the seeds follow them: the hex
///        byte strings of the device codec tests (the specs' worked
///        examples and the tests' own streams), the "Vector" blocks of
///        docs/bms-protocol.md and docs/bodydata-format.md, the reply
///        examples of docs/bee-protocol.md, and the rig, scenario and
///        motion files of scenarios/ with the built-in motions.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/capture/capture.hpp"
#include "core/motion/gestures.hpp"
#include "tests/core/bms/doc_vectors.hpp"

namespace director::fuzz {

namespace seedfs = std::filesystem;
using Corpus = std::map<std::string, std::vector<bytes::Bytes>>;

inline std::string readAll(const seedfs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline bytes::Bytes asBytes(std::string_view s) {
  return {s.begin(), s.end()};
}

/// The string literals of the sources in `dir` whose names start with
/// `prefix` that are hex byte strings ("44 44 03 0A"), two bytes or more.
inline std::vector<bytes::Bytes> hexLiterals(const seedfs::path& dir, const std::string& prefix) {
  static const std::regex literal(R"re("((?:[0-9A-Fa-f]{2} )+[0-9A-Fa-f]{2})")re");
  std::vector<bytes::Bytes> out;
  std::vector<seedfs::path> files;
  for (const auto& e : seedfs::directory_iterator(dir)) {
    if (e.path().filename().string().rfind(prefix, 0) == 0 && e.path().extension() == ".cpp")
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const std::string text = readAll(f);
    for (std::sregex_iterator it(text.begin(), text.end(), literal), end; it != end; ++it) {
      if (auto b = bytes::fromHex((*it)[1].str())) out.push_back(*b);
    }
  }
  return out;
}

/// The files in `dir` ending in `extension`, whole, in name order.
inline std::vector<bytes::Bytes> filesIn(const seedfs::path& dir, const std::string& extension,
                                         const std::string& skipPrefix = "") {
  std::vector<seedfs::path> paths;
  if (!seedfs::exists(dir)) return {};
  for (const auto& e : seedfs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == extension && (skipPrefix.empty() || name.rfind(skipPrefix, 0) != 0))
      paths.push_back(e.path());
  }
  std::sort(paths.begin(), paths.end());
  std::vector<bytes::Bytes> out;
  for (const auto& p : paths) out.push_back(asBytes(readAll(p)));
  return out;
}

/// `options` option bytes, then `body`, for each option set.
inline void withOptions(std::vector<bytes::Bytes>& out, const std::vector<bytes::Bytes>& bodies,
                        const std::vector<bytes::Bytes>& optionSets) {
  for (const auto& body : bodies) {
    for (const auto& options : optionSets) {
      bytes::Bytes seed = options;
      seed.insert(seed.end(), body.begin(), body.end());
      out.push_back(std::move(seed));
    }
  }
}

/// Every target's seeds, from the repository at `root`.
inline Corpus seedCorpus(const seedfs::path& root) {
  Corpus c;
  const auto tests = root / "tests" / "drivers";
  const auto fob = hexLiterals(tests / "flock_of_birds", "");
  withOptions(c["fob_decoder"], fob, {{0x00}, {0x08}, {0x3F}, {0x45}, {0xC6}});
  const auto glove = hexLiterals(tests / "cyberglove", "");
  withOptions(c["glove_decoder"], glove,
              {{0x00, 0x00, 0x00}, {0x92, 0x00, 0x07}, {0xF2, 0x06, 0x01}, {0x81, 0x02, 0x20}});
  const auto iscan = hexLiterals(tests / "eyetracker", "iscan");
  withOptions(c["iscan_decoder"], iscan, {{0x03, 0x00}, {0x83, 0x04}, {0x00, 0x1F}});
  const auto asl = hexLiterals(tests / "eyetracker", "asl");
  withOptions(c["asl_decoder"], asl, {{0x00}, {0x85}, {0x1F}});

  // BMS: each vector alone, and a whole session (client and server sides).
  const auto protocol = bms::testing::docVectorsAt((root / "docs" / "bms-protocol.md").string());
  std::vector<bytes::Bytes> messages;
  bytes::Bytes session;
  for (const char* name : {"welcome", "calibration_eye", "data_eye", "data_tor", "error_rate"}) {
    if (!protocol.count(name)) continue;
    messages.push_back(protocol.at(name));
    session.insert(session.end(), protocol.at(name).begin(), protocol.at(name).end());
  }
  for (const char* name : {"hello_stream", "hello_polled", "configure", "poll"}) {
    if (protocol.count(name)) messages.push_back(protocol.at(name));
  }
  messages.push_back(session);
  withOptions(c["bms_wire"], messages, {{0x00}, {0x03}, {0x2F}});
  // bms_session steps: 4n+0 = n client bytes, 1 = a model update, 4n+2 =
  // n ms pass, 4n+3 = take n messages.
  for (const char* hello : {"hello_stream", "hello_polled"}) {
    if (!protocol.count(hello)) continue;
    bytes::Bytes steps = {0x7F, 0x04};  // all parts available, a queue of 5
    const auto& h = protocol.at(hello);
    steps.push_back(static_cast<std::uint8_t>(h.size() * 4));
    steps.insert(steps.end(), h.begin(), h.end());
    for (int i = 0; i < 6; ++i) {
      steps.push_back(0x01);
      steps.push_back(0x2A);  // 10 ms
      if (protocol.count("poll")) {
        steps.push_back(static_cast<std::uint8_t>(protocol.at("poll").size() * 4));
        steps.insert(steps.end(), protocol.at("poll").begin(), protocol.at("poll").end());
      }
      steps.push_back(0x0B);  // take two
    }
    if (protocol.count("configure")) {
      steps.push_back(static_cast<std::uint8_t>(protocol.at("configure").size() * 4));
      steps.insert(steps.end(), protocol.at("configure").begin(), protocol.at("configure").end());
    }
    steps.push_back(0xFF);
    c["bms_session"].push_back(steps);
  }

  // The bee: the reply examples' command lines, and the thesis's lines.
  std::vector<bytes::Bytes> bee;
  std::string lines;
  std::istringstream doc(readAll(root / "docs" / "bee-protocol.md"));
  for (std::string line; std::getline(doc, line);) {
    if (line.rfind("> ", 0) == 0) lines += line.substr(2) + "\n";
  }
  lines +=
      "fly 30 0.5 0.5 0.5 0.5\r\nbounce 30 0.5 0.5 0.5 0.5\ncontrol 3 wings wrist\n"
      "data left.wrist.pitch 60 1 2 3 4\nframes on\nframes off\n# comment\n\nquit\n";
  withOptions(c["bee_line"], {asBytes(lines)}, {{0x00, 0xFF}, {0x07, 0x10}, {0x3F, 0x01}});

  // A capture of golden bytes in both directions, with every event kind.
  capture::Header header{{"device", "flock"}, {"created-by", "fuzz seeds"}};
  bytes::Bytes file = capture::encodeHeader(header);
  Instant at{};
  for (std::size_t i = 0; i < fob.size() && i < 8; ++i) {
    capture::Event e;
    e.at = at += std::chrono::microseconds(100);
    e.direction = i % 2 ? link::Direction::HostToDevice : link::Direction::DeviceToHost;
    e.data = fob[i];
    capture::appendEvent(file, e);
  }
  for (const auto kind : {capture::EventKind::LineSettings, capture::EventKind::ModemControl,
                          capture::EventKind::Hangup, capture::EventKind::Note}) {
    capture::Event e;
    e.kind = kind;
    e.at = at += std::chrono::milliseconds(1);
    e.data = asBytes("115200 8N1");
    capture::appendEvent(file, e);
  }
  c["capture_reader"].push_back(file);

  const auto recording =
      bms::testing::docVectorsAt((root / "docs" / "bodydata-format.md").string());
  if (recording.count("recording")) {
    withOptions(c["recording_reader"], {recording.at("recording")}, {{0x00}, {0x01}, {0xFF}});
  }

  // The loaders: the repository's own files and the built-in motions.
  c["rig_loader"] = filesIn(root / "scenarios", ".yaml");
  for (auto& f : filesIn(root / "scenarios" / "rigs", ".yaml")) c["rig_loader"].push_back(f);
  c["scenario_loader"] = filesIn(root / "scenarios", ".yaml", "rig-");
  for (auto& f : filesIn(root / "tests" / "scenario" / "data", ".yaml"))
    c["scenario_loader"].push_back(f);
  c["motion_loader"] = filesIn(root / "scenarios" / "motion", ".yaml");
  for (std::string_view name : motion::builtinScriptNames()) {
    if (auto text = motion::builtinScriptText(name)) c["motion_loader"].push_back(asBytes(*text));
  }
  return c;
}

}  // namespace director::fuzz

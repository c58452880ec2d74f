// SPDX-License-Identifier: MIT
/// @file
/// @brief Byte captures: every byte on a link with its instant and
///        direction, plus line events. Golden transcripts are made of these.
///
/// File format (docs/capture-format.md): the magic line
/// "DIRECTOR-CAPTURE 1\n", then frames (core/framing.hpp). The first frame
/// is the header, "key: value" lines of UTF-8 text. Each later frame is one
/// event: u8 kind, u8 direction, i64 LE instant in ns, then the payload
/// (the bytes, or UTF-8 text for line events).
///
/// This file is pure (encode, decode, format); writing files is io/'s job.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/bytes.hpp"
#include "core/link/link.hpp"

namespace director::capture {

inline constexpr std::string_view kMagic = "DIRECTOR-CAPTURE 1\n";

enum class EventKind : std::uint8_t {
  Bytes = 0,         ///< bytes on the line in `direction`
  LineSettings = 1,  ///< text: "115200 8N1" (the end that changed them is `direction`'s sender)
  ModemControl = 2,  ///< text: "RTS=1 DTR=0"
  Hangup = 3,        ///< text: the reason
  Note = 4,          ///< text: anything the recorder wants in the transcript
};

struct Event {
  Instant at{};
  EventKind kind = EventKind::Bytes;
  link::Direction direction = link::Direction::HostToDevice;
  bytes::Bytes data;  ///< the bytes, or the text for line events
  friend bool operator==(const Event&, const Event&) = default;

  [[nodiscard]] std::string text() const { return {data.begin(), data.end()}; }
};

/// Header fields, e.g. device, link, line, created-by, scenario.
using Header = std::map<std::string, std::string>;

[[nodiscard]] bytes::Bytes encodeHeader(const Header& header);
void appendEvent(bytes::Bytes& out, const Event& event);

struct Capture {
  Header header;
  std::vector<Event> events;
  /// Set when the data ended inside a frame or a frame was damaged; every
  /// complete event before that point is in `events`.
  std::optional<std::string> problem;
  /// The problem is damage (a bad length, CRC or event in the middle of
  /// the data), not a torn tail (a writer stopped mid-frame).
  bool damaged = false;
};

/// Decodes a whole capture file's contents. Fails (nullopt, with `error`)
/// only when the magic or header is missing; a torn tail is not a failure.
[[nodiscard]] std::optional<Capture> decode(bytes::ByteSpan data, std::string* error = nullptr);

/// One event as a line: "     0.001234567  H>D  4F 01" for bytes,
/// "     0.001300000  H>D  -- RTS=0 DTR=1" for line events. Instants are
/// relative to `origin`.
[[nodiscard]] std::string formatEvent(const Event& event, Instant origin = kTimeZero);

/// The whole capture as text: header lines prefixed with '#', then events.
/// Text from the file (header values, notes, hang-up reasons) is printed
/// through text::printable, so a note cannot move the terminal's cursor.
[[nodiscard]] std::string formatCapture(const Capture& capture, bool relativeToFirst = true);

/// Joins consecutive Bytes events of one direction whose instants are
/// within `gap` of each other, so a transcript shows records, not single
/// bytes. The joined event keeps the first byte's instant.
[[nodiscard]] std::vector<Event> coalesce(const std::vector<Event>& events, Duration gap);

/// Receives events as a link carries them.
class Sink {
 public:
  virtual ~Sink() = default;
  virtual void record(const Event& event) = 0;
};

/// Keeps every event in memory (tests, golden transcripts).
class MemorySink final : public Sink {
 public:
  void record(const Event& event) override { events.push_back(event); }
  std::vector<Event> events;
};

}  // namespace director::capture

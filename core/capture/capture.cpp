// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements capture.hpp: Byte captures.
#include "core/capture/capture.hpp"

#include <cstdio>

#include "core/framing.hpp"
#include "core/text.hpp"

namespace director::capture {

bytes::Bytes encodeHeader(const Header& header) {
  bytes::Bytes out(kMagic.begin(), kMagic.end());
  framing::appendFrame(out, framing::encodeTextHeader(header));
  return out;
}

void appendEvent(bytes::Bytes& out, const Event& event) {
  bytes::Bytes payload;
  payload.reserve(10 + event.data.size());
  payload.push_back(static_cast<std::uint8_t>(event.kind));
  payload.push_back(static_cast<std::uint8_t>(event.direction));
  bytes::putU64LE(payload, static_cast<std::uint64_t>(event.at.time_since_epoch().count()));
  payload.insert(payload.end(), event.data.begin(), event.data.end());
  framing::appendFrame(out, payload);
}

std::optional<Capture> decode(bytes::ByteSpan data, std::string* error) {
  auto fail = [&](std::string why) -> std::optional<Capture> {
    if (error) *error = std::move(why);
    return std::nullopt;
  };
  if (data.size() < kMagic.size() ||
      std::string_view(reinterpret_cast<const char*>(data.data()), kMagic.size()) != kMagic) {
    return fail("not a Director capture (missing \"DIRECTOR-CAPTURE 1\" magic)");
  }
  framing::FrameReader reader(data.subspan(kMagic.size()));
  bytes::ByteSpan payload;
  if (reader.next(payload) != framing::FrameReader::Result::Frame) {
    return fail("capture header is missing or damaged: " + reader.problem());
  }
  Capture capture;
  capture.header = framing::parseTextHeader(payload);
  for (;;) {
    const auto result = reader.next(payload);
    if (result == framing::FrameReader::Result::End) break;
    if (result != framing::FrameReader::Result::Frame) {
      capture.problem = reader.problem();
      capture.damaged = result == framing::FrameReader::Result::Corrupt;
      break;
    }
    if (payload.size() < 10 || payload[0] > static_cast<std::uint8_t>(EventKind::Note) ||
        payload[1] > 1) {
      capture.problem = "malformed event frame at offset " +
                        std::to_string(kMagic.size() + reader.offset());
      capture.damaged = true;
      break;
    }
    Event e;
    e.kind = static_cast<EventKind>(payload[0]);
    e.direction = static_cast<link::Direction>(payload[1]);
    e.at = Instant{Duration{static_cast<std::int64_t>(bytes::getU64LE(payload, 2))}};
    e.data.assign(payload.begin() + 10, payload.end());
    capture.events.push_back(std::move(e));
  }
  return capture;
}

std::string formatEvent(const Event& event, Instant origin) {
  char stamp[32];
  const Duration rel = event.at - origin;
  const std::int64_t ns = rel.count();
  std::snprintf(stamp, sizeof stamp, "%s%5lld.%09lld", ns < 0 ? "-" : " ",
                static_cast<long long>((ns < 0 ? -ns : ns) / 1'000'000'000),
                static_cast<long long>((ns < 0 ? -ns : ns) % 1'000'000'000));
  std::string line = stamp;
  line += "  ";
  line += link::directionArrow(event.direction);
  line += "  ";
  switch (event.kind) {
    case EventKind::Bytes: line += bytes::toHex(event.data); break;
    case EventKind::LineSettings:
      line += "-- line " + text::printable(event.text());
      break;
    case EventKind::ModemControl:
      line += "-- " + text::printable(event.text());
      break;
    case EventKind::Hangup:
      line += "-- hang-up: " + text::printable(event.text());
      break;
    case EventKind::Note:
      line += "-- note: " + text::printable(event.text());
      break;
  }
  return line;
}

std::string formatCapture(const Capture& capture, bool relativeToFirst) {
  std::string out;
  for (const auto& [key, value] : capture.header)
    out += "# " + text::printable(key) + ": " + text::printable(value) + "\n";
  const Instant origin =
      relativeToFirst && !capture.events.empty() ? capture.events.front().at : kTimeZero;
  for (const Event& e : capture.events) out += formatEvent(e, origin) + "\n";
  if (capture.problem) out += "# " + text::printable(*capture.problem) + "\n";
  return out;
}

std::vector<Event> coalesce(const std::vector<Event>& events, Duration gap) {
  std::vector<Event> out;
  Instant lastByteAt{};
  for (const Event& e : events) {
    if (!out.empty() && e.kind == EventKind::Bytes && out.back().kind == EventKind::Bytes &&
        out.back().direction == e.direction && e.at - lastByteAt <= gap) {
      out.back().data.insert(out.back().data.end(), e.data.begin(), e.data.end());
    } else {
      out.push_back(e);
    }
    lastByteAt = e.at;
  }
  return out;
}

}  // namespace director::capture

// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements recording.hpp: Recorded motion (Table 4.1 "record motion", "playback motion",
///        "interact with partner").
#include "core/director/recording.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/bms/recording.hpp"
#include "core/creatures/bee_protocol.hpp"

namespace director::control {
namespace {

constexpr std::string_view kHeader = "# director motion v1";
constexpr std::size_t kFields = 3 + body::kDofCount + 3 * body::kPointCount + 3;

}  // namespace

const body::BodyFrame& Recording::at(Duration offset) const {
  const Instant t = frames.front().updatedAt + offset;
  auto it = std::upper_bound(frames.begin(), frames.end(), t,
                             [](Instant v, const body::BodyFrame& f) { return v < f.updatedAt; });
  return it == frames.begin() ? frames.front() : *(it - 1);
}

std::string formatRecording(const Recording& r) {
  using creatures::formatNumber;
  std::string out(kHeader);
  out += '\n';
  if (r.frames.empty()) return out;
  const Instant t0 = r.frames.front().updatedAt;
  for (const auto& f : r.frames) {
    out += formatNumber(toSeconds(f.updatedAt - t0));
    out += ' ' + std::to_string(f.sequence) + ' ' + std::to_string(f.stale);
    for (double a : f.angleDeg) out += ' ' + formatNumber(a);
    for (const auto& p : f.positionCm) {
      for (int i = 0; i < 3; ++i) out += ' ' + formatNumber(p[i]);
    }
    for (int i = 0; i < 3; ++i) out += ' ' + formatNumber(f.torsoEulerDeg[i]);
    out += '\n';
  }
  return out;
}

Recording parseRecording(std::string_view text, Status& status, Instant origin) {
  Recording r;
  if (text.starts_with(bms::kRecordingMagic)) {  // a body-data recording (director record)
    auto recorded = bms::framesFromRecording(
        bytes::ByteSpan(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), status);
    if (!status) return {};
    const Instant t0 = recorded.frames.front().updatedAt;
    for (body::BodyFrame& f : recorded.frames) f.updatedAt = origin + (f.updatedAt - t0);
    r.frames = std::move(recorded.frames);
    return r;
  }
  status = Status::ok();
  std::size_t lineNo = 0;
  bool header = false;
  while (!text.empty()) {
    const auto nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    if (!header) {
      if (line != kHeader) {
        status = {Errc::InvalidArgument,
                  "motion file: first line must be '" + std::string(kHeader) + "'"};
        return {};
      }
      header = true;
      continue;
    }
    std::vector<double> v;
    v.reserve(kFields);
    const char* p = line.data();
    const char* end = line.data() + line.size();
    while (p < end) {
      while (p < end && *p == ' ') ++p;
      if (p >= end) break;
      double x = 0.0;
      const auto res = std::from_chars(p, end, x);
      if (res.ec != std::errc{} || !std::isfinite(x)) {
        status = {Errc::InvalidArgument,
                  "motion file line " + std::to_string(lineNo) + ": not a number"};
        return {};
      }
      v.push_back(x);
      p = res.ptr;
    }
    if (v.size() != kFields) {
      status = {Errc::InvalidArgument, "motion file line " + std::to_string(lineNo) +
                                           ": expected " + std::to_string(kFields) +
                                           " numbers, found " + std::to_string(v.size())};
      return {};
    }
    body::BodyFrame f;
    f.updatedAt = origin + fromSeconds(v[0]);
    if (!r.frames.empty() && f.updatedAt <= r.frames.back().updatedAt) {
      status = {Errc::InvalidArgument,
                "motion file line " + std::to_string(lineNo) + ": time goes backwards"};
      return {};
    }
    f.sequence = static_cast<std::uint64_t>(v[1]);
    f.stale = static_cast<body::PartMask>(v[2]);
    std::size_t i = 3;
    for (auto& a : f.angleDeg) a = v[i++];
    for (auto& pos : f.positionCm) {
      for (int k = 0; k < 3; ++k) pos[k] = v[i++];
    }
    for (int k = 0; k < 3; ++k) f.torsoEulerDeg[k] = v[i++];
    r.frames.push_back(f);
  }
  if (!header) status = {Errc::InvalidArgument, "motion file is empty"};
  return r;
}

}  // namespace director::control

// SPDX-License-Identifier: MIT
/// @file
/// @brief The shared fault table, the text grammar and the loss bounds
///        (faults.hpp).
#include "core/device/faults.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/text.hpp"

namespace director::device {
namespace {

using T = FaultTarget;
using L = LossRule;

// One row per kind. docs/scenarios.md § Faults and § Assertions list the
// same names, parameters and bounds.
constexpr std::array<FaultKindInfo, 13> kShared{{
    {fault::kLoseByte, T::Device, kParamIndex | kParamBird, 0, L::Bytes, true,
     "the next record goes out without byte `index`"},
    {fault::kGarbage, T::Device, kParamCount | kParamBird, 0, L::Bytes, false,
     "`count` random bytes go out before the next record"},
    {fault::kTruncate, T::Device, kParamCount | kParamBird, 0, L::Record, true,
     "the next record is cut after `count` bytes"},
    {fault::kFlip, T::Device, kParamIndex | kParamMask | kParamBird, 0, L::Bytes, false,
     "byte `index` of the next record is XORed with `mask`"},
    {fault::kSilence, T::Device, kParamFor | kParamBird, 0, L::Stop, true,
     "the device hangs for `for`: no output, input ignored"},
    {fault::kReset, T::Device, kParamBird, 0, L::Stop, false,
     "the device restarts by itself (a power glitch)"},
    {fault::kUnplug, T::Device, kParamFor, 0, L::Stop, true,
     "the sensor comes off for `for` (for ever without it)"},
    {fault::kDrop, T::Line, kParamCount, 0, L::Bytes, true, "`count` bytes vanish from the line"},
    {fault::kFlip, T::Line, kParamMask, 0, L::Bytes, false, "one byte is XORed with `mask`"},
    {fault::kGarbage, T::Line, kParamCount, 0, L::Bytes, false, "`count` random bytes are inserted"},
    {fault::kTruncate, T::Line, 0, 0, L::Record, true, "the rest of a write is lost"},
    {fault::kStall, T::Line, kParamFor, 0, L::Stall, false, "the line holds for `for`"},
    {fault::kHangUp, T::Line, 0, 0, L::Stop, true, "the cable is pulled: both ends see a hang-up"},
}};

struct ParamName {
  FaultParam param;
  std::string_view key;
};
constexpr std::array<ParamName, 6> kParams{{
    {kParamCount, "count"},
    {kParamIndex, "index"},
    {kParamMask, "mask"},
    {kParamFor, "for"},
    {kParamBird, "bird"},
    {kParamCode, "code"},
}};

std::uint8_t paramsGiven(const Fault& f) {
  std::uint8_t p = 0;
  if (f.count) p |= kParamCount;
  if (f.index) p |= kParamIndex;
  if (f.mask) p |= kParamMask;
  if (f.duration) p |= kParamFor;
  if (f.bird != 0) p |= kParamBird;
  if (f.code) p |= kParamCode;
  return p;
}

std::string keysOf(std::uint8_t params) {
  std::string out;
  for (const ParamName& p : kParams) {
    if (params & p.param) out += (out.empty() ? "" : ", ") + std::string(p.key);
  }
  return out.empty() ? "none" : out;
}

// A whole number, decimal or 0x-hexadecimal.
std::optional<std::uint32_t> wholeNumber(std::string_view s) {
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    std::uint32_t v = 0;
    const auto [ptr, ec] = std::from_chars(s.data() + 2, s.data() + s.size(), v, 16);
    if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
    return v;
  }
  return text::parseInteger<std::uint32_t>(s);
}

std::string seconds(Duration d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", toSeconds(d));
  return buf;
}

}  // namespace

std::span<const FaultKindInfo> sharedFaultKinds() { return kShared; }

const FaultKindInfo* findFaultKind(std::string_view name, FaultTarget target,
                                   std::span<const FaultKindInfo> deviceKinds) {
  for (const FaultKindInfo& k : deviceKinds) {
    if (k.name == name && k.target == target) return &k;
  }
  for (const FaultKindInfo& k : kShared) {
    if (k.name == name && k.target == target) return &k;
  }
  return nullptr;
}

std::vector<std::string_view> faultKindNames(FaultTarget target,
                                             std::span<const FaultKindInfo> deviceKinds) {
  std::vector<std::string_view> out;
  for (const FaultKindInfo& k : kShared) {
    if (k.target == target) out.push_back(k.name);
  }
  for (const FaultKindInfo& k : deviceKinds) {
    if (k.target == target && std::find(out.begin(), out.end(), k.name) == out.end())
      out.push_back(k.name);
  }
  return out;
}

std::string faultKindList(std::span<const std::string_view> names) {
  std::string out;
  for (std::string_view n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

std::string Fault::describe() const {
  std::string out = kind + "@" + seconds(at);
  std::string opts;
  auto add = [&](std::string_view key, const std::string& value) {
    opts += (opts.empty() ? "" : ",") + std::string(key) + "=" + value;
  };
  if (count) add("count", std::to_string(*count));
  if (index) add("index", std::to_string(*index));
  if (mask) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "0x%02X", *mask);
    add("mask", buf);
  }
  if (duration) add("for", seconds(*duration));
  if (bird != 0) add("bird", std::to_string(bird));
  if (code) add("code", std::to_string(*code));
  return opts.empty() ? out : out + ":" + opts;
}

Status checkFault(const Fault& f, const FaultKindInfo& info) {
  const std::uint8_t extra = paramsGiven(f) & static_cast<std::uint8_t>(~info.params);
  if (extra != 0) {
    return {Errc::InvalidArgument, "'" + std::string(info.name) + "' takes no " + keysOf(extra) +
                                       " (it takes: " + keysOf(info.params) + ")"};
  }
  const std::uint8_t missing = info.required & static_cast<std::uint8_t>(~paramsGiven(f));
  if (missing != 0)
    return {Errc::InvalidArgument, "'" + std::string(info.name) + "' needs " + keysOf(missing)};
  if (f.mask && *f.mask == 0) return {Errc::InvalidArgument, "mask must be 0x01..0xFF"};
  if (f.duration && *f.duration < Duration::zero())
    return {Errc::InvalidArgument, "'for' cannot be negative"};
  if (f.bird < 0) return {Errc::InvalidArgument, "bird must be an FBB address (0: the first)"};
  return Status::ok();
}

std::optional<Fault> parseFault(std::string_view text, std::span<const FaultKindInfo> deviceKinds,
                                std::string* error) {
  auto fail = [&](std::string why) -> std::optional<Fault> {
    if (error) *error = "fault '" + std::string(text) + "': " + std::move(why);
    return std::nullopt;
  };
  const auto kinds = [&] {
    return faultKindList(faultKindNames(FaultTarget::Device, deviceKinds));
  };
  const auto at = text.find('@');
  if (at == std::string_view::npos) return fail("expected KIND@WHEN[:key=value,...]");
  Fault f;
  f.kind = std::string(text.substr(0, at));
  const FaultKindInfo* info = findFaultKind(f.kind, FaultTarget::Device, deviceKinds);
  if (!info) return fail("unknown kind (" + kinds() + ")");
  std::string_view rest = text.substr(at + 1);
  const auto colon = rest.find(':');
  const auto when = text::parseDuration(rest.substr(0, colon));
  if (!when) return fail("bad instant: seconds from the start, or a duration such as 300ms");
  f.at = *when;
  std::string_view options = colon == std::string_view::npos ? std::string_view{}
                                                             : rest.substr(colon + 1);
  if (colon != std::string_view::npos && options.empty()) return fail("nothing after ':'");
  while (!options.empty()) {
    const auto comma = options.find(',');
    const std::string_view kv = options.substr(0, comma);
    options = comma == std::string_view::npos ? std::string_view{} : options.substr(comma + 1);
    const auto eq = kv.find('=');
    if (eq == std::string_view::npos)
      return fail("expected key=value, got '" + std::string(kv) + "'");
    const std::string_view key = kv.substr(0, eq);
    const std::string_view value = kv.substr(eq + 1);
    if (key == "for") {
      const auto d = text::parseDuration(value);
      if (!d) return fail("for: expected a duration (1.5, 200ms)");
      f.duration = *d;
      continue;
    }
    const auto v = wholeNumber(value);
    if (!v) return fail(std::string(key) + ": expected a whole number");
    if (key == "count") {
      f.count = *v;
    } else if (key == "index") {
      f.index = *v;
    } else if (key == "mask") {
      if (*v == 0 || *v > 0xFF) return fail("mask must be 0x01..0xFF");
      f.mask = static_cast<std::uint8_t>(*v);
    } else if (key == "bird") {
      f.bird = static_cast<int>(*v);
    } else if (key == "code") {
      f.code = *v;
    } else {
      return fail("unknown key '" + std::string(key) + "' (count, index, mask, for, bird, code)");
    }
  }
  if (Status s = checkFault(f, *info); !s) return fail(s.reason());
  return f;
}

std::uint64_t lossBound(const Fault& f, const FaultKindInfo& info, double recordBytes,
                        double rateHz, double recoverySeconds) {
  const double rec = std::max(1.0, recordBytes);
  const auto records = [](double n) { return static_cast<std::uint64_t>(std::ceil(n)); };
  switch (info.loss) {
    case LossRule::None:
      return 0;
    case LossRule::Bytes:
      // The records the bytes touch, and the next while the decoder
      // resynchronises.
      return records(f.count.value_or(1) / rec) + 2;
    case LossRule::Record:
      return 2;
    case LossRule::Stall:
      return records(toSeconds(f.lasting()) * rateHz) + 2;
    case LossRule::Stop:
      // What would have been sent until the device delivers again.
      return records((std::max(toSeconds(f.lasting()), 0.0) + recoverySeconds) * rateHz) + 2;
  }
  return 0;
}

Status unsupportedFault(std::string_view device, std::string_view kind,
                        std::span<const std::string_view> supported) {
  return {Errc::InvalidArgument, std::string(device) + " has no '" + std::string(kind) +
                                     "' fault (" + faultKindList(supported) + ")"};
}

}  // namespace director::device

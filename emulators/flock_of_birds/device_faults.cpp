// SPDX-License-Identifier: MIT
#include "emulators/flock_of_birds/device_faults.hpp"

#include <array>
#include <cstdlib>
#include <utility>

#include "drivers/flock_of_birds/protocol.hpp"

namespace director::fob::emu {
namespace {

constexpr std::array<std::pair<DeviceFaultKind, std::string_view>, 7> kNames{{
    {DeviceFaultKind::DropPhasingByte, "drop-phase"},
    {DeviceFaultKind::GarbageBurst, "garbage"},
    {DeviceFaultKind::TruncateRecord, "truncate"},
    {DeviceFaultKind::FlipBits, "flip"},
    {DeviceFaultKind::BirdError, "error"},
    {DeviceFaultKind::Silence, "silence"},
    {DeviceFaultKind::ResetMidStream, "reset"},
}};

std::optional<double> parseNumber(std::string_view s) {
  if (s.empty()) return std::nullopt;
  const std::string copy(s);
  char* end = nullptr;
  const bool isHex = copy.size() > 2 && copy[0] == '0' && (copy[1] == 'x' || copy[1] == 'X');
  const double v = isHex ? static_cast<double>(std::strtoul(copy.c_str(), &end, 16))
                         : std::strtod(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size()) return std::nullopt;
  return v;
}

}  // namespace

std::string_view deviceFaultKindName(DeviceFaultKind kind) {
  for (const auto& [k, name] : kNames) {
    if (k == kind) return name;
  }
  return "?";
}

std::optional<DeviceFaultKind> parseDeviceFaultKind(std::string_view name) {
  for (const auto& [k, n] : kNames) {
    if (n == name) return k;
  }
  return std::nullopt;
}

std::string DeviceFault::describe() const {
  std::string s(deviceFaultKindName(kind));
  if (address != 0) s += " bird " + std::to_string(address);
  switch (kind) {
    case DeviceFaultKind::GarbageBurst:
      s += ", " + std::to_string(count) + " bytes";
      break;
    case DeviceFaultKind::TruncateRecord:
      s += ", keep " + std::to_string(count) + " bytes";
      break;
    case DeviceFaultKind::FlipBits:
      s += ", byte " + std::to_string(index) + " ^ " + std::to_string(mask);
      break;
    case DeviceFaultKind::BirdError:
      s += ", " + describeError(code);
      break;
    case DeviceFaultKind::Silence:
      s += ", " + formatDuration(duration);
      break;
    default:
      break;
  }
  return s;
}

std::optional<ScheduledDeviceFault> parseScheduledDeviceFault(std::string_view text,
                                                              std::string* error) {
  auto fail = [&](std::string why) -> std::optional<ScheduledDeviceFault> {
    if (error) *error = "device fault '" + std::string(text) + "': " + std::move(why);
    return std::nullopt;
  };
  const auto at = text.find('@');
  if (at == std::string_view::npos) return fail("expected KIND@SECONDS[:key=value,...]");
  const auto kind = parseDeviceFaultKind(text.substr(0, at));
  if (!kind) {
    return fail("unknown kind (drop-phase, garbage, truncate, flip, error, silence, reset)");
  }
  std::string_view rest = text.substr(at + 1);
  const auto colon = rest.find(':');
  const auto seconds = parseNumber(rest.substr(0, colon));
  if (!seconds || *seconds < 0) return fail("bad instant (seconds from the start)");
  ScheduledDeviceFault out;
  out.fault.kind = *kind;
  out.after = fromSeconds(*seconds);
  if (colon == std::string_view::npos) return out;
  std::string_view options = rest.substr(colon + 1);
  while (!options.empty()) {
    const auto comma = options.find(',');
    const std::string_view kv = options.substr(0, comma);
    options = comma == std::string_view::npos ? std::string_view{} : options.substr(comma + 1);
    const auto eq = kv.find('=');
    if (eq == std::string_view::npos)
      return fail("expected key=value, got '" + std::string(kv) + "'");
    const std::string_view key = kv.substr(0, eq);
    const auto value = parseNumber(kv.substr(eq + 1));
    if (!value || *value < 0) return fail("bad value for " + std::string(key));
    const auto v = static_cast<std::uint32_t>(*value);
    if (key == "bird") {
      out.fault.address = static_cast<int>(v);
    } else if (key == "count") {
      out.fault.count = v;
    } else if (key == "index") {
      out.fault.index = v;
    } else if (key == "mask") {
      if (v == 0 || v > 0xFF) return fail("mask must be 1..0xFF");
      out.fault.mask = static_cast<std::uint8_t>(v);
    } else if (key == "code") {
      if (!errorInfo(static_cast<std::uint8_t>(v)) || v == 0)
        return fail("code must be 1..35 (§7)");
      out.fault.code = static_cast<std::uint8_t>(v);
    } else if (key == "for") {
      out.fault.duration = fromSeconds(*value);
    } else {
      return fail("unknown key '" + std::string(key) + "' (bird, count, index, mask, code, for)");
    }
  }
  return out;
}

}  // namespace director::fob::emu

// SPDX-License-Identifier: MIT
#include "emulators/cyberglove/fault_plan.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <utility>

#include "core/text.hpp"

namespace director::glove {
namespace {

struct KindName {
  DeviceFault::Kind kind;
  std::string_view name;
  bool needsArg;
};

constexpr std::array kKinds{
    KindName{DeviceFault::Kind::Unplug, "unplug", false},
    KindName{DeviceFault::Kind::Replug, "replug", false},
    KindName{DeviceFault::Kind::Garbage, "garbage", true},
    KindName{DeviceFault::Kind::LoseByte, "lose-byte", true},
    KindName{DeviceFault::Kind::Truncate, "truncate", true},
    KindName{DeviceFault::Kind::Silence, "silence", true},
    KindName{DeviceFault::Kind::Reset, "reset", false},
};

/// Non-negative seconds, a bare number (the plan's unit).
std::optional<double> seconds(std::string_view word) {
  const auto v = text::parseNumber(word);
  return v && *v >= 0 ? v : std::nullopt;
}

std::string formatSeconds(Duration d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", toSeconds(d));
  return buf;
}

}  // namespace

std::string DeviceFault::describe() const {
  std::string name;
  for (const KindName& k : kKinds) {
    if (k.kind == kind) name = k.name;
  }
  std::string t = name + "@" + formatSeconds(at);
  switch (kind) {
    case Kind::Garbage:
    case Kind::LoseByte:
    case Kind::Truncate:
      t += ":" + std::to_string(count);
      break;
    case Kind::Silence:
      t += ":" + formatSeconds(duration);
      break;
    default:
      break;
  }
  return t;
}

std::optional<DeviceFault> parseDeviceFault(std::string_view text, std::string* error) {
  auto fail = [&](std::string why) -> std::optional<DeviceFault> {
    if (error) *error = "bad device fault '" + std::string(text) + "': " + std::move(why);
    return std::nullopt;
  };
  const std::size_t atSign = text.find('@');
  if (atSign == std::string_view::npos) return fail("expected KIND@SECONDS[:ARG]");
  const std::string_view name = text.substr(0, atSign);
  std::string_view rest = text.substr(atSign + 1);
  std::string_view arg;
  if (const std::size_t colon = rest.find(':'); colon != std::string_view::npos) {
    arg = rest.substr(colon + 1);
    rest = rest.substr(0, colon);
  }
  const KindName* kind = nullptr;
  for (const KindName& k : kKinds) {
    if (k.name == name) kind = &k;
  }
  if (!kind) {
    return fail("unknown kind (unplug, replug, garbage, lose-byte, truncate, silence, reset)");
  }
  const auto when = seconds(rest);
  if (!when) return fail("the time is seconds >= 0");
  DeviceFault f;
  f.kind = kind->kind;
  f.at = fromSeconds(*when);
  if (kind->needsArg == arg.empty()) {
    return fail(kind->needsArg ? std::string(name) + " needs :ARG"
                               : std::string(name) + " takes no :ARG");
  }
  if (f.kind == DeviceFault::Kind::Silence) {
    const auto d = seconds(arg);
    if (!d || *d <= 0) return fail("silence needs :SECONDS > 0");
    f.duration = fromSeconds(*d);
  } else if (kind->needsArg) {
    std::uint32_t n = 0;
    const auto r = std::from_chars(arg.data(), arg.data() + arg.size(), n);
    if (r.ec != std::errc{} || r.ptr != arg.data() + arg.size() ||
        (f.kind == DeviceFault::Kind::Garbage && (n == 0 || n > 65536))) {
      return fail("the argument is a whole number (garbage: 1..65536 bytes)");
    }
    f.count = n;
  }
  return f;
}

void applyFault(GloveDevice& device, const DeviceFault& fault) {
  switch (fault.kind) {
    case DeviceFault::Kind::Unplug:
      device.unplug();
      return;
    case DeviceFault::Kind::Replug:
      device.replug();
      return;
    case DeviceFault::Kind::Garbage:
      device.emitGarbage(fault.count);
      return;
    case DeviceFault::Kind::LoseByte:
      device.loseByteOfNextRecord(fault.count);
      return;
    case DeviceFault::Kind::Truncate:
      device.truncateNextRecord(fault.count);
      return;
    case DeviceFault::Kind::Silence:
      device.silence(fault.duration);
      return;
    case DeviceFault::Kind::Reset:
      device.powerCycle();
      return;
  }
}

void DeviceFaultPlan::schedule(const DeviceFault& fault, Instant origin) {
  auto timer = std::make_unique<Timer>(executor_);
  timer->armAt(origin + fault.at, [this, fault] {
    applyFault(device_, fault);
    ++fired_;
  });
  timers_.push_back(std::move(timer));
}

}  // namespace director::glove

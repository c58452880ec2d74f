// SPDX-License-Identifier: MIT
/// @file
/// @brief Faults only the device itself can make (as opposed to faults on
///        the wire, which SimWire and the io links inject through
///        core/link/faults.hpp).
///
/// A record fault changes the next record a bird emits: the bytes are never
/// sent, so they take no line time (unlike a wire drop, where the
/// character still occupies the line). The others change the device's
/// state.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/time.hpp"

namespace director::fob::emu {

enum class DeviceFaultKind : std::uint8_t {
  DropPhasingByte,  ///< the next record goes out without its first byte
  GarbageBurst,     ///< `count` random bytes go out just before the next record
  TruncateRecord,   ///< the next record is cut after `count` bytes
  FlipBits,         ///< byte `index` of the next record is XORed with `mask`
  BirdError,        ///< the bird raises error `code` (§7); a FATAL one stops the flock
  Silence,          ///< the device hangs: no output, input ignored, for `duration` (reset ends it)
  ResetMidStream,   ///< the device resets itself (a power glitch): power-up state of §1.5
};

[[nodiscard]] std::string_view deviceFaultKindName(DeviceFaultKind kind);
[[nodiscard]] std::optional<DeviceFaultKind> parseDeviceFaultKind(std::string_view name);

struct DeviceFault {
  DeviceFaultKind kind = DeviceFaultKind::DropPhasingByte;
  /// FBB address of the bird it hits; 0 with a flock: the first bird that
  /// emits a record (record faults) or the master (the others).
  int address = 0;
  std::uint32_t count = 8;   ///< GarbageBurst: bytes; TruncateRecord: bytes kept
  std::uint32_t index = 0;   ///< FlipBits: byte of the record
  std::uint8_t mask = 0x01;  ///< FlipBits
  std::uint8_t code = 32;    ///< BirdError: §7 code (32: sensor saturated)
  Duration duration = 1s;    ///< Silence

  [[nodiscard]] std::string describe() const;
};

/// A fault and when it fires, for command lines and scenario files.
struct ScheduledDeviceFault {
  DeviceFault fault;
  Duration after{};  ///< from the start of the run
};

/// Parses "KIND@SECONDS[:key=value,...]", e.g. "drop-phase@3",
/// "garbage@2.5:count=20", "error@4:bird=3,code=32", "silence@6:for=1.5",
/// "flip@1:bird=2,index=3,mask=0x40", "truncate@2:count=5", "reset@8".
/// Keys: bird, count, index, mask, code, for (seconds). nullopt with a
/// reason in `error` on anything else.
[[nodiscard]] std::optional<ScheduledDeviceFault> parseScheduledDeviceFault(std::string_view text,
                                                                            std::string* error);

}  // namespace director::fob::emu

// SPDX-License-Identifier: MIT
/// @file
/// @brief Device faults (the ones only the glove can make) as values, a
///        text form for the command line and the bench, and a plan that
///        fires them at instants.
///
/// Wire faults (dropped, flipped or inserted bytes, stalls, hang-ups) belong
/// to the link (core/link/faults.hpp); these are faults of the device
/// itself, aimed at records and at the firmware.
///
/// Text form: KIND@SECONDS[:ARG]
///   unplug@5          the glove's cable comes out (records carry e g)
///   replug@6.5        and goes back in
///   garbage@10:32     32 random bytes between records
///   lose-byte@3:5     the next record goes out without its byte 5
///   truncate@4:10     only the first 10 bytes of the next record go out
///   silence@20:1.5    the firmware hangs for 1.5 s
///   reset@30          the CGIU restarts by itself
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/executor.hpp"
#include "emulators/cyberglove/device.hpp"

namespace director::glove {

struct DeviceFault {
  enum class Kind : std::uint8_t { Unplug, Replug, Garbage, LoseByte, Truncate, Silence, Reset };
  Kind kind = Kind::Unplug;
  Duration at{};            ///< from the plan's origin
  std::uint32_t count = 0;  ///< Garbage: bytes; LoseByte: offset; Truncate: bytes kept
  Duration duration{};      ///< Silence

  [[nodiscard]] std::string describe() const;  ///< the text form
};

[[nodiscard]] std::optional<DeviceFault> parseDeviceFault(std::string_view text,
                                                          std::string* error);

/// Applies one fault to the device now.
void applyFault(GloveDevice& device, const DeviceFault& fault);

/// Fires faults at origin + fault.at. Owns its timers: destroying the plan
/// cancels what has not fired.
class DeviceFaultPlan {
 public:
  DeviceFaultPlan(Executor& executor, GloveDevice& device) : executor_(executor), device_(device) {}
  void schedule(const DeviceFault& fault, Instant origin);
  [[nodiscard]] std::size_t fired() const { return fired_; }

 private:
  Executor& executor_;
  GloveDevice& device_;
  std::vector<std::unique_ptr<Timer>> timers_;
  std::size_t fired_ = 0;
};

}  // namespace director::glove

// SPDX-License-Identifier: MIT
/// @file
/// @brief The one fault model: the kinds of fault every serial device
///        shares and the line faults, one table of their names, parameters
///        and loss bounds, one text grammar and one parser, and one value
///        every emulator's inject() takes. Each device adds only its own
///        kinds (a bird error, a blink) as rows of its own table.
///
/// Text form (the command line's `--fault`, docs/scenarios.md § Faults):
///
///     KIND@WHEN[:key=value,...]
///
///   WHEN is seconds after the start (`3`, `2.5`) or a duration (`300ms`);
///   keys are `count`, `index`, `mask`, `for` (a duration: `1.5`, `200ms`),
///   `bird` (the FBB address; 0 the first bird or the master) and `code`.
///   A key the kind does not take is an error. Examples: `lost-byte@3`,
///   `garbage@2.5:count=20`, `silence@6:for=1.5`, `flip@1:index=3,mask=0x40`,
///   `unplug@5:for=1`, `error@4:bird=3,code=32`, `blink@300ms:for=200ms`.
///
/// Scenario files carry the same fields as YAML keys (`at`, `count`,
/// `index`, `mask`, `for`, `bird`, `code`), checked by the same rules.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.hpp"
#include "core/time.hpp"

namespace director::device {

/// Shared device-fault kinds: every serial device may make them.
namespace fault {
inline constexpr std::string_view kLoseByte = "lost-byte";  ///< the next record without byte `index`
inline constexpr std::string_view kGarbage = "garbage";     ///< `count` random bytes before the next record
inline constexpr std::string_view kTruncate = "truncate";   ///< the next record cut after `count` bytes
inline constexpr std::string_view kFlip = "flip";  ///< byte `index` of the next record XOR `mask`
inline constexpr std::string_view kSilence = "silence";  ///< no output, input ignored, for `for`
inline constexpr std::string_view kReset = "reset";      ///< the device restarts by itself
inline constexpr std::string_view kUnplug = "unplug";    ///< the sensor comes off for `for`
// Line faults (core/link/faults.hpp, applied by the link between the ends).
inline constexpr std::string_view kDrop = "drop";  ///< `count` bytes vanish from the line
inline constexpr std::string_view kStall = "stall";       ///< the line holds for `for`
inline constexpr std::string_view kHangUp = "hang-up";    ///< the cable is pulled
}  // namespace fault

/// Where a fault is made.
enum class FaultTarget : std::uint8_t {
  Device,  ///< by the emulated device itself (emulators/*), on `device:`
  Line,    ///< by the link (SimWire), on `link:`
};

/// The parameters a fault kind takes (a bit set).
enum FaultParam : std::uint8_t {
  kParamCount = 1 << 0,
  kParamIndex = 1 << 1,
  kParamMask = 1 << 2,
  kParamFor = 1 << 3,
  kParamBird = 1 << 4,
  kParamCode = 1 << 5,
};

/// How many records a fault may cost, for the loss assertion
/// (docs/scenarios.md § Assertions).
enum class LossRule : std::uint8_t {
  None,     ///< costs nothing the host could count
  Bytes,    ///< damages the records its bytes touch: ⌈count / record bytes⌉ + 2
  Record,   ///< damages one record and maybe the next: 2
  Stall,    ///< holds the stream for `for`: ⌈for × rate⌉ + 2
  Stop,     ///< stops the stream until the device is back: ⌈(for + recovery) × rate⌉ + 2
};

/// One row of a fault table.
struct FaultKindInfo {
  std::string_view name;
  FaultTarget target = FaultTarget::Device;
  std::uint8_t params = 0;    ///< FaultParam bits it takes
  std::uint8_t required = 0;  ///< FaultParam bits it needs
  LossRule loss = LossRule::None;
  bool mustCost = false;  ///< always costs at least one record
  std::string_view help;  ///< one line for usage texts
};

/// The shared device kinds and the line kinds.
[[nodiscard]] std::span<const FaultKindInfo> sharedFaultKinds();
/// A row by name and target among the shared kinds and `deviceKinds`;
/// nullptr if none.
[[nodiscard]] const FaultKindInfo* findFaultKind(std::string_view name, FaultTarget target,
                                                 std::span<const FaultKindInfo> deviceKinds = {});
/// The names of the rows of `target` (shared, then `deviceKinds`), for
/// messages: "drop, flip, garbage, truncate, stall, hang-up".
[[nodiscard]] std::vector<std::string_view> faultKindNames(
    FaultTarget target, std::span<const FaultKindInfo> deviceKinds = {});
/// "lost-byte, garbage, ..." for error messages.
[[nodiscard]] std::string faultKindList(std::span<const std::string_view> names);

/// One fault, as the scenario file, `director emulate --fault` and the
/// emulators' inject() share it. Unset parameters take the device's
/// defaults.
struct Fault {
  std::string kind;  ///< a row's name
  Duration at{};     ///< after the start of the run (or of the emulator)
  std::optional<std::uint32_t> count;  ///< garbage: bytes; truncate: bytes kept; drop: bytes
  std::optional<std::uint32_t> index;  ///< lost-byte, flip: which byte of the next record
  std::optional<std::uint8_t> mask;    ///< flip: the bits (default 0x01)
  std::optional<Duration> duration;    ///< `for`: silence, unplug, stall, blink
  int bird = 0;                        ///< FBB address; 0: the first bird or the master
  std::optional<std::uint32_t> code;   ///< a device's own value (a §7 error code)

  /// A fault of `kind` with every parameter at the device's default.
  [[nodiscard]] static Fault of(std::string_view kind) {
    Fault f;
    f.kind = std::string(kind);
    return f;
  }
  [[nodiscard]] bool is(std::string_view k) const { return kind == k; }
  /// `for`, or 1 s when unset (the stop-loss bound's default).
  [[nodiscard]] Duration lasting() const { return duration.value_or(std::chrono::seconds(1)); }
  /// The text form, "garbage@2.5:count=20".
  [[nodiscard]] std::string describe() const;
};

/// Checks `f` against its row: every parameter given is one the kind
/// takes, and every one it needs is given.
[[nodiscard]] Status checkFault(const Fault& f, const FaultKindInfo& info);

/// Parses the text form of a device fault against the shared device kinds
/// plus `deviceKinds`.
[[nodiscard]] std::optional<Fault> parseFault(std::string_view text,
                                              std::span<const FaultKindInfo> deviceKinds,
                                              std::string* error);

/// The records a fault may cost at most (LossRule), given one record's
/// bytes, the record rate and the measured recovery after it.
[[nodiscard]] std::uint64_t lossBound(const Fault& f, const FaultKindInfo& info, double recordBytes,
                                      double rateHz, double recoverySeconds);

/// For a kind a device cannot make: "the eye tracker has no 'reset' fault
/// (blink, garbage, lost-byte, truncate, silence)".
[[nodiscard]] Status unsupportedFault(std::string_view device, std::string_view kind,
                                      std::span<const std::string_view> supported);

}  // namespace director::device

// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated eye tracker: a device model on an Executor and a
///        link::DeviceEnd, built on the driver's codecs (spec §4).
///
/// A video-field clock runs from power-on at the configured rate (60 Hz as
/// in the thesis rig; 59.94, 120, 240 selectable, §4). At each field the
/// model reads its EyeSensorSource and, while output is on, writes exactly
/// one record as one write() (the DeviceEnd paces it at the device baud).
/// It never sends faster than the wire: the link paces the bytes. On the
/// device's own field timeline a record may wait behind one other (a UART
/// transmit buffer); a field that would find more queued is skipped and
/// counted (the line cannot carry the rate). Judging this on the field
/// timeline, not the executor's now(), keeps a late real-time tick from
/// costing a record. A line that really stays busy (a stall fault) makes
/// the model skip fields once its output lags the field clock by more than
/// kMaxOutputLag.
///
/// ISCAN (§2, §4): silent until a start byte (0x84 or 0x80) arrives; stop
/// (0x88 or 0x81) silences it; markers 0x00..0x7F received while output is
/// on become the serin0 channel's value; other bytes are ignored and
/// counted. Loss of track sends every word as zero. ASL (§3, §4): streams
/// from power-on (no host commands exist), frame number +1 per field.
///
/// Faults the device itself makes (`inject`): loss of track for a while,
/// garbage bytes, a lost byte, a truncated record, silence. Faults of the
/// line (drop, flip, stall, hang-up, ...) belong to the link
/// (core/link/faults.hpp) and are not duplicated here.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "core/executor.hpp"
#include "core/link/link.hpp"
#include "core/random.hpp"
#include "core/status.hpp"
#include "drivers/eyetracker/asl.hpp"
#include "drivers/eyetracker/iscan.hpp"
#include "drivers/eyetracker/sample.hpp"
#include "emulators/eyetracker/sensor_source.hpp"

namespace director::eye {

/// How far the device's output may fall behind its field clock on a busy
/// line (a stall) before it skips fields: its output buffer, about 15
/// records at 60 Hz.
inline constexpr Duration kMaxOutputLag = std::chrono::milliseconds(250);

/// §4 sample rates.
inline constexpr std::array<double, 4> kEyeRatesHz{59.94, 60.0, 120.0, 240.0};
/// "59.94", "60", "240" (shortest form), for messages.
[[nodiscard]] std::string formatHz(double hz);

struct EyeDeviceConfig {
  EyeProtocol protocol = EyeProtocol::Iscan;
  double rateHz = 60.0;
  /// ISCAN channels, in DQW order (§4 default: pupil H/V, CR H/V).
  IscanLayout layout;
  /// The device UART; nullopt = the protocol default (115200 / 57600 8N1).
  std::optional<link::LineSettings> line;
  /// ASL: counts per eye-image pixel for horz/vert (= P - CR) and pupil
  /// (= diameter). Our choice: the spec gives no ASL units (§3.3).
  double aslCountsPerPixel = 10.0;
  std::uint64_t seed = 1;  ///< garbage bytes
};

enum class EyeFaultKind : std::uint8_t {
  LossOfTrack,      ///< a blink: no pupil lock for `duration`
  Garbage,          ///< `count` random bytes go out just before the next record
  LostByte,         ///< the next record goes out without its byte `byteIndex`
  TruncatedRecord,  ///< the next record goes out cut to its first `keepBytes` bytes
  Silence,          ///< nothing goes out for `duration`, or (untilStart) until a start byte
};

[[nodiscard]] std::string_view eyeFaultKindName(EyeFaultKind kind);

struct EyeDeviceFault {
  EyeFaultKind kind = EyeFaultKind::LossOfTrack;
  /// Takes effect at the first field at or after this instant; nullopt:
  /// the next field. Record faults (Garbage, LostByte, TruncatedRecord)
  /// hit the first record sent from then on.
  std::optional<Instant> at;
  Duration duration{};          ///< LossOfTrack, Silence
  std::uint32_t count = 1;      ///< Garbage
  std::uint32_t byteIndex = 2;  ///< LostByte (clamped to the record); 2 = first data byte
  std::uint32_t keepBytes = 0;  ///< TruncatedRecord; 0 = half the record
  bool untilStart = false;      ///< Silence (ISCAN): output off until a start byte

  /// "blink for 200.000 ms at 5.000000000" with `at` relative to `origin`.
  [[nodiscard]] std::string describe(Instant origin = kTimeZero) const;
};

/// Parses the CLI form: "blink:200ms", "loss-of-track:1s", "garbage:5",
/// "lost-byte[:INDEX]", "truncate[:KEEP]", "silence:2s", "silence:until-start";
/// an optional "@T" (seconds, or with ms/s suffix) sets `at` to `origin + T`.
[[nodiscard]] std::optional<EyeDeviceFault> parseEyeDeviceFault(std::string_view text,
                                                                Instant origin, Status* error);

struct EyeDeviceCounters {
  std::uint64_t fields = 0;       ///< field clock ticks since power-on
  std::uint64_t recordsSent = 0;  ///< records written (whole or damaged)
  std::uint64_t bytesSent = 0;
  std::uint64_t fieldsSkippedLineBusy = 0;  ///< the line cannot carry the rate
  std::uint64_t fieldsSkippedBacklog = 0;   ///< output lagged by more than kMaxOutputLag
  std::uint64_t fieldsSilenced = 0;         ///< output on, but a Silence fault held it
  std::uint64_t lossOfTrackRecords = 0;
  std::uint64_t startCommands = 0;
  std::uint64_t stopCommands = 0;
  std::uint64_t markers = 0;  ///< marker bytes recorded (output on)
  std::uint64_t markersIgnored =
      0;  ///< marker bytes while output was off (§2.2: only while tracking)
  std::uint64_t unknownBytes = 0;  ///< undocumented commands (ISCAN), any byte (ASL)
  std::uint64_t faultsApplied = 0;
};

/// One record as it left the device, for tests and for the bench's latency
/// correlation (SampleTiming::measured).
struct SentRecord {
  std::int64_t field = 0;
  Instant measured{};  ///< the field's sample instant
  EyeReading reading;  ///< what the source said (tracking already forced by faults)
  std::variant<IscanPacket, AslRecord> record;  ///< the clean record
  bytes::Bytes bytes;                           ///< the bytes written, after device faults
  bool damaged = false;                         ///< a device fault changed the bytes
};

class EyeDevice {
 public:
  using SentHandler = std::function<void(const SentRecord&)>;
  /// Output switched on or off: by a host byte (`hostByte`), by power-on /
  /// power-off, or by a Silence-until-start fault (nullopt).
  using OutputHandler = std::function<void(bool on, std::optional<std::uint8_t> hostByte, Instant)>;

  /// `source` must outlive the device.
  EyeDevice(Executor& executor, link::DeviceEnd& device, EyeSensorSource& source,
            EyeDeviceConfig config = {});
  ~EyeDevice();
  EyeDevice(const EyeDevice&) = delete;
  EyeDevice& operator=(const EyeDevice&) = delete;

  [[nodiscard]] static Status validate(const EyeDeviceConfig& config);

  /// Sets the device UART and starts the field clock (first field now).
  /// ASL output starts at once; ISCAN waits for a start byte.
  Status powerOn();
  void powerOff();

  /// Schedules a device fault (see EyeDeviceFault). InvalidArgument for a
  /// fault the protocol cannot have (Silence until start on ASL).
  Status inject(const EyeDeviceFault& fault);

  void onRecordSent(SentHandler handler) { sentHandler_ = std::move(handler); }
  void onOutputChanged(OutputHandler handler) { outputHandler_ = std::move(handler); }

  [[nodiscard]] bool poweredOn() const { return fieldClock_.running(); }
  /// Output on: ISCAN between start and stop, ASL while powered.
  [[nodiscard]] bool outputOn() const { return outputOn_; }
  [[nodiscard]] const EyeDeviceCounters& counters() const { return counters_; }
  [[nodiscard]] const EyeDeviceConfig& config() const { return config_; }
  [[nodiscard]] link::LineSettings lineSettings() const;
  /// The instant of field k of the current power-on.
  [[nodiscard]] Instant fieldInstant(std::int64_t k) const { return fieldClock_.tickInstant(k); }
  /// Bytes of one clean record.
  [[nodiscard]] std::size_t recordLength() const;
  /// The ISCAN serin0 value: the last marker recorded.
  [[nodiscard]] std::uint8_t lastMarker() const { return lastMarker_; }

 private:
  void field(std::int64_t k, Instant scheduled);
  void receive(bytes::ByteSpan bytes);
  void setOutput(bool on, std::optional<std::uint8_t> hostByte);
  void startDueFaults(Instant scheduled);
  [[nodiscard]] std::variant<IscanPacket, AslRecord> encodeReading(const EyeReading& reading,
                                                                   std::int64_t k) const;

  Executor& executor_;
  link::DeviceEnd& device_;
  EyeSensorSource& source_;
  EyeDeviceConfig config_;
  PeriodicTimer fieldClock_;
  SentHandler sentHandler_;
  OutputHandler outputHandler_;
  EyeDeviceCounters counters_;
  Rng rng_;
  bool outputOn_ = false;
  std::uint8_t lastMarker_ = 0;
  std::deque<EyeDeviceFault> pendingFaults_;  ///< sorted by `at`
  std::deque<EyeDeviceFault> recordFaults_;   ///< due; wait for the next record
  std::optional<Instant> blinkUntil_;
  std::optional<Instant> silentUntil_;
  /// When the line would be free had every field run on time.
  Instant idealLineFree_ = Instant::min();
};

}  // namespace director::eye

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
/// Faults the device itself makes (`inject`, emulators/eyetracker/faults.hpp):
/// a blink, garbage bytes, a lost byte, a truncated record, silence (for a
/// while, or until the next start byte). Faults of the line (drop, flip,
/// stall, hang-up, ...) belong to the link (core/link/faults.hpp) and are
/// not duplicated here.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "core/device/faults.hpp"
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

  /// A device fault, from the next field on (a record fault hits the next
  /// record sent). InvalidArgument for a kind the tracker does not make, a
  /// blink without `for`, or silence until start on ASL.
  Status inject(const device::Fault& fault);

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
  // A fault as the field clock applies it.
  enum class FaultKind : std::uint8_t { Blink, Garbage, LostByte, Truncate, Silence, UntilStart };
  struct PendingFault {
    FaultKind kind = FaultKind::Blink;
    Instant at{};                 ///< takes effect at the first field at or after it
    Duration duration{};          ///< Blink, Silence
    std::uint32_t count = 1;      ///< Garbage
    std::uint32_t byteIndex = 2;  ///< LostByte (clamped to the record); 2 = first data byte
    std::uint32_t keepBytes = 0;  ///< Truncate; 0 = half the record
  };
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
  std::deque<PendingFault> pendingFaults_;  ///< in the order injected (`at` ascending)
  std::deque<PendingFault> recordFaults_;   ///< due; wait for the next record
  std::optional<Instant> blinkUntil_;
  std::optional<Instant> silentUntil_;
  /// When the line would be free had every field run on time.
  Instant idealLineFree_ = Instant::min();
};

}  // namespace director::eye

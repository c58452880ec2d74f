// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated CyberGlove Interface Unit (CGIU) with an 18- or
///        22-sensor glove: a device-side state machine on a
///        `link::DeviceEnd`, built on the driver's codec (spec §11).
///
/// It decodes host bytes with `CommandDecoder`, answers every command of
/// the command table byte-exactly, and encodes records with the same
/// layout table the host decodes with. Records are digitised at the
/// instant they start (the sensor source is read then) and leave the device
/// after the §6.2 digitising time; streamed records start every `T` period
/// on absolute deadlines, or back to back when T is shorter than a record
/// needs, in which case they carry `e s` (§6.2). Output goes through the
/// DeviceEnd, which paces it at the line's baud.
///
/// Choices where the spec is UNCERTAIN are the §11 proposal unless noted in
/// docs/cyberglove.md; each is named where it is implemented.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "core/device/faults.hpp"
#include "core/executor.hpp"
#include "core/link/link.hpp"
#include "core/random.hpp"
#include "drivers/cyberglove/codec.hpp"
#include "emulators/cyberglove/sensor_source.hpp"

namespace director::glove {

/// The choices a real CGIU may make differently where the spec is
/// UNCERTAIN. The defaults are the ones every known parser accepts (§11);
/// the others exist so that driver tests can prove the driver accepts
/// every variant the spec lists.
struct DeviceVariants {
  bool timestampFlagBit7 = true;         ///< §4.3: VISTA never saw bit 7 set
  std::uint8_t timestampStandIn = 0x01;  ///< §4.3: the non-zero stand-in for a 0 byte
  bool unknownEchoesCommand = false;     ///< §2: `? X e ? 00` (PYSER's order) instead of `e ? 00`
  bool setErrorBare = false;             ///< §2: `e n 00` instead of `X e n 00`
  bool unpluggedSendsSensors = true;     ///< §4.5 / §12.3: false sends `G e g 00`
  bool stopReply = true;                 ///< §2.1: `03 00` after Ctrl-C (LIKELY only)
  bool answersReset = true;              ///< §9.13: PUPPET's hardware ignored ^R
  bool knowsVersion = true;  ///< §3.5: `?V` is LIKELY only; false answers it as unknown
};

struct DeviceConfig {
  std::uint8_t sensors = 18;  ///< 18 or 22
  Hand hand = Hand::Right;
  std::uint32_t baud = 115200;  ///< the CGIU's power-up rate (§1 emulator default)
  bool cyberTouch = false;      ///< `?P` byte2 bit1 (§3.3)
  /// `?V`: two big-endian words (§3.5). Our values: nothing documents real ones.
  std::uint16_t firmwareVersion = 0x0100;
  std::uint16_t formatVersion = 0x0001;
  std::string infoText;          ///< `?i`; empty = a generated text containing "CyberGlove"
  SamplePeriod powerUpPeriod{};  ///< §11: T = (1152, 1), a choice (real default unknown)
  Duration resetDuration = kResetDuration;  ///< §2.1: ~1.75 s
  std::uint32_t timerStart = 0;             ///< the §4.3 counter at power-up (to test the wrap)
  /// After a spontaneous restart (powerCycle()), send `12 0D 0A 00` as after
  /// Ctrl-R. UNCERTAIN: nothing says whether a CGIU announces a restart.
  bool bannerOnRestart = true;
  std::uint64_t seed = 1;  ///< garbage bytes of emitGarbage()
  DeviceVariants variants;
};

/// The settable state (§3.2, §11 defaults).
struct DeviceState {
  std::uint32_t mask = kMask18;       ///< M as set (records use M & K)
  std::uint8_t valuesPerRecord = 18;  ///< N as set
  bool statusByte = false;            ///< U
  bool timestamp = false;             ///< D
  bool filter = true;                 ///< F
  bool switchLight = true;            ///< J
  bool light = false;                 ///< L
  bool switchOn = false;              ///< W / the wrist switch
  bool quantized = false;             ///< Q (stored; no effect on values is documented)
  bool binarySync = false;            ///< Y
  bool asciiSync = false;             ///< y
  SamplePeriod period;                ///< T
  std::uint8_t baudCode = 0x00;       ///< B
  std::array<std::uint8_t, kMaxSensors> offsets{};  ///< C (stored and echoed, §3.4)
  std::array<std::uint8_t, kMaxSensors> gains{};
  std::array<std::uint8_t, 6> actuators{};  ///< A (CyberTouch)
};

struct DeviceCounters {
  std::uint64_t commands = 0;          ///< commands acted on
  std::uint64_t unknownCommands = 0;   ///< answered e?
  std::uint64_t badNumbers = 0;        ///< answered en
  std::uint64_t records = 0;           ///< records sent (binary and ASCII; damaged ones too)
  std::uint64_t recordsTooFast = 0;    ///< of those, with e s
  std::uint64_t recordsUnplugged = 0;  ///< with e g
  std::uint64_t bytesIgnored = 0;      ///< input dropped while streaming, restarting or hung
  std::uint64_t bytesSuppressed = 0;   ///< output dropped by silence() or truncateNextRecord()
  std::uint64_t garbageBytes = 0;
  std::uint64_t resets = 0;
  std::uint64_t syncPulsesMissed = 0;  ///< external-sync pulses that came while busy (e y)
};

class GloveDevice {
 public:
  /// Sets the device end to 8N1 at `config.baud` and listens on it. The
  /// source must outlive the device.
  GloveDevice(Executor& executor, link::DeviceEnd& device, SensorSource& source,
              DeviceConfig config = {});
  ~GloveDevice();
  GloveDevice(const GloveDevice&) = delete;
  GloveDevice& operator=(const GloveDevice&) = delete;

  void setSource(SensorSource& source) { source_ = &source; }

  // --- faults only the device can make ---------------------------------------------------
  /// A device fault, now (emulators/cyberglove/faults.hpp lists the kinds
  /// and their defaults): one of the calls below. An unplug with `for` is
  /// plugged back after it. InvalidArgument for a kind the glove does not make.
  Status inject(const device::Fault& fault);
  /// The glove's cable comes out of the CGIU: records carry `e g`, status
  /// bit0 = 0, `?G` = 1 (§4.5, §9.10). The source's own `plugged` also counts.
  void unplug();
  void replug();
  /// `count` random bytes go out now, after anything already queued (so
  /// between records).
  void emitGarbage(std::size_t count);
  /// The next record goes out without its byte at `offset` (clamped to the
  /// record; 0 is the header).
  void loseByteOfNextRecord(std::size_t offset);
  /// Only the first `keep` bytes of the next record go out.
  void truncateNextRecord(std::size_t keep);
  /// The firmware hangs for `d`: nothing goes out, input is dropped;
  /// afterwards it carries on where it was (a stream resumes).
  void silence(Duration d);
  /// A spontaneous restart (power glitch): as Ctrl-R, without the command.
  void powerCycle();
  /// One pulse on the external-sync input (§3.2 `Y`/`y`): while streaming
  /// with sync on, each pulse triggers a record; a pulse while the previous
  /// one is still being digitised or sent is missed and the next record
  /// carries `e y`.
  void syncPulse();

  // --- observation -------------------------------------------------------------------------
  [[nodiscard]] const DeviceState& state() const { return state_; }
  [[nodiscard]] const DeviceConfig& config() const { return config_; }
  [[nodiscard]] const DeviceCounters& counters() const { return counters_; }
  [[nodiscard]] bool streaming() const { return streaming_; }
  [[nodiscard]] bool restarting() const { return restarting_; }
  [[nodiscard]] bool plugged() const { return plugged_; }
  [[nodiscard]] std::uint32_t hardwareMask() const { return hardwareMask_; }
  /// The record format the current state gives (§4.1: N = min(N, |M & K|)).
  [[nodiscard]] RecordFormat recordFormat() const;
  /// §6.2: digitising plus wire time of one record at the device's baud.
  [[nodiscard]] Duration recordCycle(bool withTooFastTail) const;
  /// The instants at which the records sent so far were sampled, in order
  /// (bounded to the last 4096): what the bench compares timing with.
  [[nodiscard]] const std::vector<Instant>& sampledAt() const { return sampledAt_; }

 private:
  void receive(std::span<const std::uint8_t> data, Instant at);
  void handle(const HostCommand& cmd);
  void send(const Bytes& bytes);
  void sendRecordBytes(Bytes bytes, ErrorSet errors);
  std::optional<ErrorCode> applySet(std::uint8_t letter, ByteSpan args);
  std::optional<Bytes> queryPayload(std::uint8_t letter);
  std::string infoText() const;
  std::string summaryText() const;
  void handleAsciiLine(const std::string& line);
  std::uint32_t flags();
  void refreshInputs(const SensorFrame& frame);
  Record buildRecord(RecordKind kind, Instant t);
  [[nodiscard]] Bytes encodeBinaryRecord(Record r) const;

  void poll(bool ascii);
  void armPollTimer();
  void abortPolls();
  void startStream(bool ascii);
  void stopStream();
  void scheduleStreamRecord();
  void acquireStreamRecord(Instant t, bool fromSync);
  void restart(std::uint8_t replyLetter, bool caret, bool announce);
  void powerUpState();

  Executor& executor_;
  link::DeviceEnd& device_;
  SensorSource* source_;
  DeviceConfig config_;
  std::uint32_t hardwareMask_;
  DeviceState state_;
  DeviceCounters counters_;
  CommandDecoder decoder_;
  std::vector<HostCommand> commands_;
  Rng rng_;

  Instant epoch_{};  ///< the §4.3 timer's zero
  bool plugged_ = true;
  bool faultUnplugged_ = false;
  bool lastPressed_ = false;
  std::array<std::uint8_t, kMaskBits> lastValues_{};  ///< what an unplugged glove repeats (§4.5)

  bool streaming_ = false;
  bool streamAscii_ = false;
  bool restarting_ = false;
  bool caretPending_ = false;  ///< streaming: saw `^`, a `c` stops (§2.1, §11)
  Instant commandAt_{};        ///< arrival of the command being handled
  Instant streamStart_{};
  std::int64_t streamIndex_ = 0;
  Instant readyAt_{};  ///< the previous record has left the device (device timeline)
  bool acquiring_ = false;
  bool syncMissed_ = false;
  Timer acquireTimer_;
  Timer sendTimer_;
  Timer pollTimer_;
  struct PendingRecord {
    Instant at;  ///< when its digitising ends and it goes out
    Bytes bytes;
    ErrorSet errors;
  };
  std::deque<PendingRecord> pollQueue_;  ///< poll records being digitised
  Timer restartTimer_;
  Timer baudTimer_;
  Timer replugTimer_;  ///< an unplug fault with `for`
  Instant silentUntil_{};

  std::optional<std::size_t> loseByte_;
  std::optional<std::size_t> truncateTo_;
  std::vector<Instant> sampledAt_;
};

}  // namespace director::glove

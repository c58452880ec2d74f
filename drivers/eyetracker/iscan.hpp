// SPDX-License-Identifier: MIT
/// @file
/// @brief ISCAN DQW "Raw Binary" serial output (spec eyetracker.md §2): the
///        channel table, the packet, the host command and marker bytes, and
///        an incremental decoder that resynchronises on any input.
///
/// Wire format (§2.3): `44 44`, then N little-endian 16-bit words, one per
/// configured (non-blank) channel in DQW channel order; no length, no
/// checksum, no terminator. Position words are tenths of an eye-image
/// pixel. Host to tracker (§2.5): single command bytes 0x80..0xFF (start /
/// stop) and marker bytes 0x00..0x7F.
///
/// One table (`kIscanParameters`) says what each channel means, its scale,
/// its signedness and its word range; encode, decode, the device model and
/// the tests all read it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/bytes.hpp"
#include "core/status.hpp"
#include "core/time.hpp"
#include "drivers/eyetracker/resync.hpp"

namespace director::eye {

/// §2.2: two banks of six channels, 12 parameters at most.
inline constexpr std::size_t kIscanMaxChannels = 12;
/// §2.3: the two header bytes, 'D' 'D'.
inline constexpr std::uint8_t kIscanHeaderByte = 0x44;

/// What a channel carries. The first four are the §4 default layout; the
/// others are the §4 "extra" channels.
enum class IscanParameter : std::uint8_t {
  PupilH,         ///< pupil centre, horizontal, eye-image pixels
  PupilV,         ///< pupil centre, vertical
  CrH,            ///< corneal reflection centre, horizontal
  CrV,            ///< corneal reflection centre, vertical
  PupilDiameter,  ///< pupil diameter, pixels
  PcrH,           ///< pupil minus CR, horizontal (signed; see the table)
  PcrV,           ///< pupil minus CR, vertical
  SerIn0,         ///< §2.2: the last marker byte (0..127) the host sent
};

/// One row of the channel table.
struct IscanParameterInfo {
  IscanParameter id;
  std::string_view name;  ///< as written in layouts and on the command line
  std::string_view description;
  /// Value of one word step: 0.1 px for positions (§2.3 "binary word is the
  /// parameter value x 10"), 1 for SerIn0.
  double unitsPerWord;
  std::string_view unit;
  /// Words are read as two's complement. §2.3 notes MWorks reads words as
  /// unsigned and pype/iLab as signed; for position channels the two agree
  /// because the range below never sets bit 15.
  bool isSigned;
  /// The range the encoder clamps to (§4: 0..0x43FF, so no word's high byte
  /// is 0x44 and a false header is impossible, §2.7).
  std::int32_t minWord;
  std::int32_t maxWord;
  /// Whether an all-zero packet test (§2.6 loss of track) considers it.
  bool trackingValue;
};

/// §4: the clamp that keeps a false `44 44` impossible (§2.7).
inline constexpr std::int32_t kIscanMaxWord = 0x43FF;

/// The channel table. P-CR channels are signed: our choice (§2.3 leaves
/// signedness open, §4 does not say how P-CR is sent). A negative value's
/// high byte is 0x80..0xFF, never 0x44, so the §2.7 guarantee still holds;
/// clamping P-CR at 0 as the position channels are would throw away half
/// of its range.
inline constexpr std::array<IscanParameterInfo, 8> kIscanParameters{{
    {IscanParameter::PupilH, "pupil_h", "pupil centre, horizontal", 0.1, "px", false, 0,
     kIscanMaxWord, true},
    {IscanParameter::PupilV, "pupil_v", "pupil centre, vertical", 0.1, "px", false, 0,
     kIscanMaxWord, true},
    {IscanParameter::CrH, "cr_h", "corneal reflection centre, horizontal", 0.1, "px", false, 0,
     kIscanMaxWord, true},
    {IscanParameter::CrV, "cr_v", "corneal reflection centre, vertical", 0.1, "px", false, 0,
     kIscanMaxWord, true},
    {IscanParameter::PupilDiameter, "pupil_diameter", "pupil diameter", 0.1, "px", false, 0,
     kIscanMaxWord, true},
    {IscanParameter::PcrH, "pcr_h", "pupil minus corneal reflection, horizontal", 0.1, "px", true,
     -32768, kIscanMaxWord, true},
    {IscanParameter::PcrV, "pcr_v", "pupil minus corneal reflection, vertical", 0.1, "px", true,
     -32768, kIscanMaxWord, true},
    {IscanParameter::SerIn0, "serin0", "last sync marker byte from the host (§2.2)", 1.0, "", false,
     0, 127, false},
}};

[[nodiscard]] const IscanParameterInfo& iscanParameterInfo(IscanParameter parameter);
[[nodiscard]] std::optional<IscanParameter> parseIscanParameter(std::string_view name);

/// Engineering value -> wire word: round(value / unitsPerWord), clamped to
/// the parameter's range (§4), as the 16-bit pattern sent.
[[nodiscard]] std::uint16_t iscanWordFromValue(IscanParameter parameter, double value);
/// Wire word -> engineering value (two's complement where the table says).
[[nodiscard]] double iscanValueFromWord(IscanParameter parameter, std::uint16_t word);

/// The configured channels, in DQW channel order 01..12 (§2.2).
class IscanLayout {
 public:
  /// The §4 default: pupil H, pupil V, CR H, CR V.
  IscanLayout();
  /// Fails on 0 or more than 12 channels or a repeated parameter (a sample
  /// could not say which copy it means).
  static std::optional<IscanLayout> make(std::vector<IscanParameter> channels, Status* error);
  /// "pupil_h,pupil_v,cr_h,cr_v" (names of kIscanParameters).
  static std::optional<IscanLayout> parse(std::string_view text, Status* error);

  [[nodiscard]] const std::vector<IscanParameter>& channels() const { return channels_; }
  [[nodiscard]] std::size_t channelCount() const { return channels_.size(); }
  /// §2.3: 2 + 2N bytes.
  [[nodiscard]] std::size_t packetLength() const { return 2 + 2 * channels_.size(); }
  /// Index of `parameter` in the packet, if configured.
  [[nodiscard]] std::optional<std::size_t> indexOf(IscanParameter parameter) const;
  [[nodiscard]] std::string toString() const;

  friend bool operator==(const IscanLayout&, const IscanLayout&) = default;

 private:
  explicit IscanLayout(std::vector<IscanParameter> channels) : channels_(std::move(channels)) {}
  std::vector<IscanParameter> channels_;
};

/// One packet's words as sent, in channel order.
struct IscanPacket {
  std::array<std::uint16_t, kIscanMaxChannels> words{};
  std::uint8_t count = 0;

  [[nodiscard]] std::span<const std::uint16_t> values() const { return {words.data(), count}; }
  friend bool operator==(const IscanPacket&, const IscanPacket&) = default;
};

/// Appends `44 44` and the words little-endian (§2.3).
void encodeIscanPacket(const IscanPacket& packet, bytes::Bytes& out);
[[nodiscard]] bytes::Bytes encodeIscanPacket(const IscanPacket& packet);

/// §2.6: the tracker sends every channel as zero when it has no pupil lock.
/// Only tracking channels count (SerIn0 carries the host's marker).
[[nodiscard]] bool iscanIsLossOfTrack(const IscanLayout& layout, const IscanPacket& packet);

/// §2.7: a word whose high byte is 0x44 is impossible in a well-framed
/// packet (the encoder clamps to 0x43FF and negative words have a high byte
/// of 0x80..0xFF), so it marks a slip: a byte lost inside a packet pulls
/// the next header into the data, and one of its two 0x44 bytes always
/// lands in a high byte.
[[nodiscard]] bool iscanWordIsImpossible(std::uint16_t word);

// --- host -> tracker (§2.5) --------------------------------------------------

/// A start/stop byte pair. §6 pitfall 1: installations differ, so the
/// driver makes them configurable and the emulator accepts both.
struct IscanCommandBytes {
  std::uint8_t start = 0x84;
  std::uint8_t stop = 0x88;
  friend bool operator==(const IscanCommandBytes&, const IscanCommandBytes&) = default;
};
/// §2.5: 0x84 / 0x88 (DQW documentation quoted by PTB; iLab).
inline constexpr IscanCommandBytes kIscanCommandsDqw{0x84, 0x88};
/// §2.5: 0x80 / 0x81 (MWorks' defaults, "other systems").
inline constexpr IscanCommandBytes kIscanCommandsAlternate{0x80, 0x81};

/// "dqw" (0x84/0x88) or "alternate" (0x80/0x81).
[[nodiscard]] std::optional<IscanCommandBytes> parseIscanCommandBytes(std::string_view name);

/// §2.5: a marker is 0x00..0x7F; InvalidArgument otherwise.
[[nodiscard]] Status checkIscanMarker(std::uint8_t value);

/// What the tracker makes of one byte from the host.
struct IscanHostByte {
  enum class Kind : std::uint8_t {
    Start,           ///< 0x84 or 0x80
    Stop,            ///< 0x88 or 0x81
    Marker,          ///< 0x00..0x7F (§2.2 SerIn0)
    UnknownCommand,  ///< another 0x80..0xFF: undocumented (§2.5), ignored
  };
  Kind kind;
  std::uint8_t value;
};
/// §4: the emulator accepts both start/stop variants.
[[nodiscard]] IscanHostByte classifyIscanHostByte(std::uint8_t value);

// --- decoding ----------------------------------------------------------------

/// One decoded packet and when its bytes arrived.
struct IscanFrame {
  IscanPacket packet;
  Instant firstByte{};  ///< arrival of the first header byte (§2.7)
  Instant lastByte{};
};

struct IscanDecoderOptions {
  /// §2.7 step 3 applied to every packet: hold each packet until the next
  /// header's two bytes confirm its length. Catches inserted bytes before a
  /// corrupt packet is delivered, at the cost of one packet period of
  /// latency (and the last packet before a stop is never delivered). Off by
  /// default: once locked, a packet is delivered as soon as it is complete,
  /// and the next header is still checked (a mismatch drops the lock).
  bool confirmEveryPacket = false;
};

/// Incremental Raw Binary decoder (§2.7). Feed any fragment; get complete
/// packets out. Algorithm:
///   1. hunt byte by byte for `44 44` at any alignment, earliest pair first
///      (so `44 44 44`, a first data byte of 0x44, frames correctly);
///   2. take 2N data bytes; a word with a high byte of 0x44 rejects the
///      candidate at once (see iscanWordIsImpossible);
///   3. while hunting, accept a candidate only when the next two bytes are
///      `44 44` again; that acquires lock;
///   4. on a rejected candidate, hunt again from one byte after its first
///      0x44; on a locked stream whose next header is wrong, drop the lock
///      (a resync) and hunt from there.
/// feed(), reset(), locked(), pending() and counters() come from
/// detail::ResyncDecoder (resync.hpp).
class IscanDecoder
    : public detail::ResyncDecoder<IscanDecoder, IscanFrame, 2 + 2 * kIscanMaxChannels + 2> {
 public:
  explicit IscanDecoder(IscanLayout layout = {}, IscanDecoderOptions options = {});

  [[nodiscard]] const IscanLayout& layout() const { return layout_; }

  /// §6 pitfall 2: when the decoder cannot lock but `44 44` pairs keep
  /// recurring at a fixed spacing other than the layout's packet length,
  /// the device is sending a different number of channels. Returns that
  /// spacing's channel count once seen three times in a row.
  [[nodiscard]] std::optional<std::size_t> suspectedChannelCount() const;

 private:
  friend class detail::ResyncDecoder<IscanDecoder, IscanFrame, 2 + 2 * kIscanMaxChannels + 2>;
  void process(std::vector<IscanFrame>& out, std::size_t& appended);
  void onReset();
  void emit(std::vector<IscanFrame>& out);
  void noteCandidate();
  [[nodiscard]] bool dataIsPossible() const;

  IscanLayout layout_;
  IscanDecoderOptions options_;
  std::size_t packetLength_;
  // Header-spacing watch for suspectedChannelCount (absolute stream offsets).
  std::optional<std::uint64_t> lastCandidateAt_;
  std::uint64_t lastSpacing_ = 0;
  int spacingRepeats_ = 0;
};

}  // namespace director::eye

// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements iscan.hpp: ISCAN DQW "Raw Binary" serial output (spec eyetracker.md §2).
#include "drivers/eyetracker/iscan.hpp"

#include <algorithm>
#include <cmath>

namespace director::eye {

const IscanParameterInfo& iscanParameterInfo(IscanParameter parameter) {
  for (const IscanParameterInfo& info : kIscanParameters) {
    if (info.id == parameter) return info;
  }
  return kIscanParameters.front();  // unreachable: every enumerator has a row
}

std::optional<IscanParameter> parseIscanParameter(std::string_view name) {
  for (const IscanParameterInfo& info : kIscanParameters) {
    if (info.name == name) return info.id;
  }
  return std::nullopt;
}

std::uint16_t iscanWordFromValue(IscanParameter parameter, double value) {
  const IscanParameterInfo& info = iscanParameterInfo(parameter);
  const double scaled = value / info.unitsPerWord;
  if (std::isnan(scaled)) return 0;
  const double clamped =
      std::clamp(scaled, static_cast<double>(info.minWord), static_cast<double>(info.maxWord));
  const auto word = static_cast<std::int32_t>(std::lround(clamped));
  return static_cast<std::uint16_t>(word);  // two's complement pattern for negative words
}

double iscanValueFromWord(IscanParameter parameter, std::uint16_t word) {
  const IscanParameterInfo& info = iscanParameterInfo(parameter);
  const std::int32_t integer =
      info.isSigned ? static_cast<std::int32_t>(static_cast<std::int16_t>(word)) : word;
  return integer * info.unitsPerWord;
}

// --- layout ------------------------------------------------------------------

IscanLayout::IscanLayout()
    : channels_{IscanParameter::PupilH, IscanParameter::PupilV, IscanParameter::CrH,
                IscanParameter::CrV} {}

std::optional<IscanLayout> IscanLayout::make(std::vector<IscanParameter> channels, Status* error) {
  auto fail = [error](std::string reason) -> std::optional<IscanLayout> {
    if (error) *error = Status(Errc::InvalidArgument, std::move(reason));
    return std::nullopt;
  };
  if (channels.empty()) return fail("an ISCAN layout needs at least one channel");
  if (channels.size() > kIscanMaxChannels) {
    return fail("an ISCAN layout has at most 12 channels (two banks of six, spec §2.2); got " +
                std::to_string(channels.size()));
  }
  for (std::size_t i = 0; i < channels.size(); ++i) {
    for (std::size_t j = i + 1; j < channels.size(); ++j) {
      if (channels[i] == channels[j]) {
        return fail("channel '" + std::string(iscanParameterInfo(channels[i]).name) +
                    "' appears twice in the layout");
      }
    }
  }
  return IscanLayout(std::move(channels));
}

std::optional<IscanLayout> IscanLayout::parse(std::string_view text, Status* error) {
  std::vector<IscanParameter> channels;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view name = text.substr(start, end - start);
    while (!name.empty() && name.front() == ' ') name.remove_prefix(1);
    while (!name.empty() && name.back() == ' ') name.remove_suffix(1);
    const auto parameter = parseIscanParameter(name);
    if (!parameter) {
      std::string known;
      for (const IscanParameterInfo& info : kIscanParameters) {
        known += (known.empty() ? "" : ", ") + std::string(info.name);
      }
      if (error) {
        *error = Status(Errc::InvalidArgument,
                        "unknown ISCAN channel '" + std::string(name) + "' (known: " + known + ")");
      }
      return std::nullopt;
    }
    channels.push_back(*parameter);
    start = end + 1;
  }
  return make(std::move(channels), error);
}

std::optional<std::size_t> IscanLayout::indexOf(IscanParameter parameter) const {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i] == parameter) return i;
  }
  return std::nullopt;
}

std::string IscanLayout::toString() const {
  std::string text;
  for (IscanParameter p : channels_) {
    if (!text.empty()) text += ',';
    text += iscanParameterInfo(p).name;
  }
  return text;
}

// --- packets -------------------------------------------------------------------

void encodeIscanPacket(const IscanPacket& packet, bytes::Bytes& out) {
  out.push_back(kIscanHeaderByte);                                        // §2.3 offset 0
  out.push_back(kIscanHeaderByte);                                        // §2.3 offset 1
  for (std::uint16_t word : packet.values()) bytes::putU16LE(out, word);  // §2.3 offset 2 + 2k
}

bytes::Bytes encodeIscanPacket(const IscanPacket& packet) {
  bytes::Bytes out;
  out.reserve(2 + 2 * packet.count);
  encodeIscanPacket(packet, out);
  return out;
}

bool iscanIsLossOfTrack(const IscanLayout& layout, const IscanPacket& packet) {
  bool anyTracking = false;
  for (std::size_t i = 0; i < layout.channelCount() && i < packet.count; ++i) {
    if (!iscanParameterInfo(layout.channels()[i]).trackingValue) continue;
    anyTracking = true;
    if (packet.words[i] != 0) return false;
  }
  return anyTracking;
}

bool iscanWordIsImpossible(std::uint16_t word) {
  return (word >> 8) == kIscanHeaderByte;
}

// --- host bytes ------------------------------------------------------------------

std::optional<IscanCommandBytes> parseIscanCommandBytes(std::string_view name) {
  if (name == "dqw" || name == "84/88") return kIscanCommandsDqw;
  if (name == "alternate" || name == "80/81") return kIscanCommandsAlternate;
  return std::nullopt;
}

Status checkIscanMarker(std::uint8_t value) {
  if (value >= 0x80) {
    return Status(Errc::InvalidArgument,
                  "an ISCAN marker is 0..127; bytes 128..255 are commands (spec §2.2)");
  }
  return Status::ok();
}

IscanHostByte classifyIscanHostByte(std::uint8_t value) {
  using Kind = IscanHostByte::Kind;
  if (value < 0x80) return {Kind::Marker, value};  // §2.2 SerIn0
  if (value == kIscanCommandsDqw.start || value == kIscanCommandsAlternate.start) {
    return {Kind::Start, value};
  }
  if (value == kIscanCommandsDqw.stop || value == kIscanCommandsAlternate.stop) {
    return {Kind::Stop, value};
  }
  return {Kind::UnknownCommand, value};  // §2.5: other commands are undocumented
}

// --- decoder ----------------------------------------------------------------------

IscanDecoder::IscanDecoder(IscanLayout layout, IscanDecoderOptions options)
    : layout_(std::move(layout)), options_(options), packetLength_(layout_.packetLength()) {}

void IscanDecoder::onReset() {
  lastCandidateAt_.reset();
  spacingRepeats_ = 0;
}

bool IscanDecoder::dataIsPossible() const {
  for (std::size_t k = 2; k + 1 < packetLength_; k += 2) {
    if (iscanWordIsImpossible(bytes::getU16LE(window_.span(packetLength_), k))) return false;
  }
  return true;
}

void IscanDecoder::emit(std::vector<IscanFrame>& out) {
  IscanFrame frame;
  frame.packet.count = static_cast<std::uint8_t>(layout_.channelCount());
  for (std::size_t i = 0; i < layout_.channelCount(); ++i) {
    frame.packet.words[i] = bytes::getU16LE(window_.span(packetLength_), 2 + 2 * i);  // §2.3 LE
  }
  frame.firstByte = window_.at(0);
  frame.lastByte = window_.at(packetLength_ - 1);
  out.push_back(frame);
  consumeRecord(packetLength_);
}

void IscanDecoder::noteCandidate() {
  const std::uint64_t offset = window_.offset();
  if (lastCandidateAt_ && offset <= *lastCandidateAt_) return;  // already seen
  if (lastCandidateAt_) {
    const std::uint64_t spacing = offset - *lastCandidateAt_;
    // `44 44 44` (a first data byte of 0x44) yields pairs one byte apart;
    // measure from the earlier one.
    if (spacing == 1) return;
    spacingRepeats_ = spacing == lastSpacing_ ? spacingRepeats_ + 1 : 1;
    lastSpacing_ = spacing;
  }
  lastCandidateAt_ = offset;
}

std::optional<std::size_t> IscanDecoder::suspectedChannelCount() const {
  if (locked_ || spacingRepeats_ < 3) return std::nullopt;
  if (lastSpacing_ == packetLength_ || lastSpacing_ % 2 != 0 || lastSpacing_ < 4) {
    return std::nullopt;
  }
  const std::size_t channels = static_cast<std::size_t>(lastSpacing_ - 2) / 2;
  if (channels > kIscanMaxChannels) return std::nullopt;
  return channels;
}

void IscanDecoder::process(std::vector<IscanFrame>& out, std::size_t& appended) {
  const auto& w = window_;
  while (w.size() > 0) {
    // Every pass starts with the byte that should be a packet's first header byte.
    if (w[0] != kIscanHeaderByte || (w.size() >= 2 && w[1] != kIscanHeaderByte)) {
      dropLock();  // §2.7 step 4: the header is not where the last packet said
      // §2.7 step 1: hunt. Neither byte of a non-pair can start the pair.
      discardFront(w[0] != kIscanHeaderByte ? 1 : 2);
      continue;
    }
    if (w.size() < 2) return;
    if (!locked_) noteCandidate();
    if (w.size() < packetLength_) return;
    // §2.7 step 2: the data of a true packet never holds a word 0x44xx.
    if (!dataIsPossible()) {
      loseLockOrReject();
      discardFront(1);  // §2.7 step 4: one byte after the first 0x44
      continue;
    }
    if (locked_ && !options_.confirmEveryPacket) {
      emit(out);
      ++appended;
      continue;
    }
    // §2.7 step 3: the next two bytes must be `44 44` again.
    if (w.size() < packetLength_ + 2) return;
    if (w[packetLength_] == kIscanHeaderByte && w[packetLength_ + 1] == kIscanHeaderByte) {
      if (acquireLock()) onReset();
      emit(out);
      ++appended;
      continue;
    }
    loseLockOrReject();
    discardFront(1);  // §2.7 step 4
  }
}

}  // namespace director::eye

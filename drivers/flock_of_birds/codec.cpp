// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements codec.hpp: The Flock of Birds codec, both directions.
#include "drivers/flock_of_birds/codec.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace director::fob {

// --- scaling -------------------------------------------------------------------

std::int16_t toCount(double value, Quantity q, double positionFullScaleIn) {
  const double counts = std::round(value / unitsPerCount(q, positionFullScaleIn));
  // §5.3: +1.0 (or +full scale) saturates to 0x7FFF; -full scale is 0x8000.
  return static_cast<std::int16_t>(std::clamp(counts, -32768.0, 32767.0));
}

double fromCount(std::int16_t count, Quantity q, double positionFullScaleIn) {
  return count * unitsPerCount(q, positionFullScaleIn);
}

double& slotOf(RecordValues& v, const WordField& f) {
  switch (f.quantity) {
    case Quantity::Position:
      return v.positionIn[f.index];
    case Quantity::Angle:
      return f.index == 0   ? v.angles.azimuthDeg
             : f.index == 1 ? v.angles.elevationDeg
                            : v.angles.rollDeg;
    case Quantity::MatrixElement:
      return v.matrix[f.index];
    case Quantity::QuaternionElement:
      return f.index == 0   ? v.quaternion.q0
             : f.index == 1 ? v.quaternion.q1
             : f.index == 2 ? v.quaternion.q2
                            : v.quaternion.q3;
  }
  return v.positionIn[0];
}

double slotOf(const RecordValues& v, const WordField& f) {
  return slotOf(const_cast<RecordValues&>(v), f);
}

RecordWords quantise(const RecordLayout& layout, const RecordValues& values, double fs) {
  RecordWords out;
  for (const WordField& f : layout.fields) {
    out.w[out.count++] = toCount(slotOf(values, f), f.quantity, fs);
  }
  return out;
}

RecordValues scale(const RecordLayout& layout, const RecordWords& words, double fs) {
  RecordValues out;
  for (std::size_t i = 0; i < layout.fields.size() && i < words.count; ++i) {
    const WordField& f = layout.fields[i];
    slotOf(out, f) = fromCount(words.w[i], f.quantity, fs);
  }
  return out;
}

void encodeRecord(const RecordShape& shape, const RecordWords& words, const RecordTrailer& trailer,
                  bytes::Bytes& out) {
  const std::size_t n = shape.layout().words();
  for (std::size_t i = 0; i < n; ++i) {
    const PackedWord p = packWord(static_cast<std::uint16_t>(words.w[i]), i == 0);
    out.push_back(p.ls);
    out.push_back(p.ms);
  }
  // §4.3 order: button, metal, group address; none carries a phasing bit.
  if (shape.button) out.push_back(trailer.button & 0x7F);
  if (shape.metal) out.push_back(trailer.metal & 0x7F);
  if (shape.groupAddress) out.push_back(trailer.address & 0x7F);
}

// --- record decoder ---------------------------------------------------------------

std::string_view discardReasonName(DiscardReason r) {
  switch (r) {
    case DiscardReason::NoPhase:
      return "no phasing bit";
    case DiscardReason::Truncated:
      return "truncated record";
    case DiscardReason::BadTrailer:
      return "trailing bytes match no expected bird";
      return "reply abandoned";
  }
  return "?";
}

void RecordDecoder::setExpected(std::vector<ExpectedRecord> expected) {
  expected_ = std::move(expected);
  maxLength_ = 0;
  for (const ExpectedRecord& e : expected_) maxLength_ = std::max(maxLength_, e.shape.length());
  nextIndex_ = 0;
  synced_ = false;
}

void RecordDecoder::expectReply(std::size_t length, std::uint32_t tag) {
  if (inRecord_ && len_ > 0) {
    // A record in progress cannot finish now: the bird answers at once.
    ++counters_.truncatedRecords;
    counters_.bytesDiscarded += len_;
    lostSinceRecord_ = true;
  }
  inRecord_ = false;
  len_ = 0;
  replyLength_ = length;
  replyTag_ = tag;
  replyBuf_.clear();
}

void RecordDecoder::cancelReply() {
  if (replyLength_ == 0) return;
  counters_.bytesDiscarded += replyBuf_.size();
  replyLength_ = 0;
  replyBuf_.clear();
}

void RecordDecoder::reset() {
  inRecord_ = false;
  len_ = 0;
  replyLength_ = 0;
  replyBuf_.clear();
  synced_ = false;
  nextIndex_ = 0;
}

DecodeEvent& RecordDecoder::nextEvent(DecodeEvent::Kind kind) {
  if (eventCount_ == events_.size()) events_.emplace_back();
  DecodeEvent& e = events_[eventCount_++];
  e.kind = kind;
  return e;
}

std::span<const DecodeEvent> RecordDecoder::feed(bytes::ByteSpan bytes, Instant at) {
  eventCount_ = 0;
  counters_.bytesIn += bytes.size();
  for (std::uint8_t b : bytes) {
    pushByte(b, at);
    ++position_;
  }
  return {events_.data(), eventCount_};
}

void RecordDecoder::discard(std::size_t n, DiscardReason reason, Instant at,
                           std::uint64_t offset) {
  if (n == 0) return;
  counters_.bytesDiscarded += n;
  lostSinceRecord_ = true;
  // Consecutive discards of the same kind over adjacent bytes fold into one event.
  if (eventCount_ > 0) {
    DecodeEvent& last = events_[eventCount_ - 1];
    if (last.kind == DecodeEvent::Kind::Discard && last.reason == reason &&
        last.offset + last.discarded == offset) {
      last.discarded += n;
      last.at = at;
      return;
    }
  }
  DecodeEvent& e = nextEvent(DecodeEvent::Kind::Discard);
  e.discarded = n;
  e.offset = offset;
  e.reason = reason;
  e.at = at;
}

void RecordDecoder::pushByte(std::uint8_t b, Instant at) {
  if (replyLength_ > 0) {
    replyBuf_.push_back(b);
    if (replyBuf_.size() == replyLength_) {
      DecodeEvent& e = nextEvent(DecodeEvent::Kind::Reply);
      e.reply.assign(replyBuf_.begin(), replyBuf_.end());
      e.replyTag = replyTag_;
      e.at = at;
      ++counters_.replies;
      replyLength_ = 0;
      replyBuf_.clear();
    }
    return;
  }
  if (b & 0x80) {  // §4.1: the phasing bit starts a record
    if (inRecord_ && len_ > 0) {
      ++counters_.truncatedRecords;
      discard(len_, DiscardReason::Truncated, at, recordStart_);
      synced_ = false;
    }
    inRecord_ = true;
    buf_[0] = b;
    len_ = 1;
    recordStart_ = position_;
    firstByte_ = at;
  } else if (!inRecord_) {
    discard(1, DiscardReason::NoPhase, at, position_);
    return;
  } else {
    buf_[len_++] = b;
  }
  tryComplete(at);
}

bool RecordDecoder::fits(const ExpectedRecord& e) const {
  const RecordShape& s = e.shape;
  if (len_ != s.length()) return false;
  std::size_t at = s.layout().dataBytes();
  if (s.button && !isButtonValue(buf_[at++])) return false;
  if (s.metal) ++at;  // any 0..127 is a metal value
  if (s.groupAddress && buf_[at] != e.address) return false;
  return true;
}

void RecordDecoder::tryComplete(Instant at) {
  if (expected_.empty()) {
    if (len_ >= kMaxRecordBytes) {
      discard(len_, DiscardReason::NoPhase, at, recordStart_);
      inRecord_ = false;
      len_ = 0;
    }
    return;
  }
  const std::size_t n = expected_.size();
  if (synced_) {
    // In step: only the next bird in the set's order may complete here.
    const ExpectedRecord& e = expected_[nextIndex_];
    if (len_ < e.shape.length()) return;
    if (fits(e)) {
      emitRecord(nextIndex_, at);
      return;
    }
    synced_ = false;  // fall through: try every expected bird
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (nextIndex_ + k) % n;
    if (fits(expected_[i])) {
      if (i != nextIndex_) ++counters_.outOfOrder;
      emitRecord(i, at);
      return;
    }
  }
  if (len_ >= maxLength_) {
    ++counters_.badTrailers;
    discard(len_, DiscardReason::BadTrailer, at, recordStart_);
    inRecord_ = false;
    len_ = 0;
  }
}

void RecordDecoder::emitRecord(std::size_t index, Instant at) {
  const ExpectedRecord& e = expected_[index];
  DecodeEvent& ev = nextEvent(DecodeEvent::Kind::Record);
  DecodedRecord& r = ev.record;
  r.expectedIndex = index;
  r.shape = e.shape;
  r.address = e.address;
  const std::size_t words = e.shape.layout().words();
  r.words.count = static_cast<std::uint8_t>(words);
  for (std::size_t i = 0; i < words; ++i) r.words.w[i] = unpackWord(buf_[2 * i], buf_[2 * i + 1]);
  std::size_t t = 2 * words;
  r.button = e.shape.button ? std::optional<std::uint8_t>(buf_[t++]) : std::nullopt;
  r.metal = e.shape.metal ? std::optional<std::uint8_t>(buf_[t++]) : std::nullopt;
  r.firstByte = firstByte_;
  r.lastByte = at;
  ev.at = at;
  ++counters_.records;
  if (lostSinceRecord_) ++counters_.resyncs;
  lostSinceRecord_ = false;
  synced_ = true;
  nextIndex_ = (index + 1) % expected_.size();
  inRecord_ = false;
  len_ = 0;
}

// --- commands -----------------------------------------------------------------------

namespace cmd {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Command withWords(std::uint8_t c, std::initializer_list<std::int16_t> words) {
  bytes::Bytes data;
  for (std::int16_t w : words) putPlainWord(data, w);
  return make(c, data);
}

std::int16_t unitCount(double v) {
  return toCount(v, Quantity::MatrixElement, 0.0);
}
std::int16_t angleCount(double deg) {
  return toCount(deg, Quantity::Angle, 0.0);
}

Command sinCos(std::uint8_t c, const Angles& a) {
  return withWords(
      c, {unitCount(std::sin(a.azimuthDeg * kDeg)), unitCount(std::cos(a.azimuthDeg * kDeg)),
          unitCount(std::sin(a.elevationDeg * kDeg)), unitCount(std::cos(a.elevationDeg * kDeg)),
          unitCount(std::sin(a.rollDeg * kDeg)), unitCount(std::cos(a.rollDeg * kDeg))});
}

}  // namespace

Command make(std::uint8_t c, std::span<const std::uint8_t> data) {
  Command out;
  out.code = c;
  out.length = static_cast<std::uint8_t>(std::min(data.size(), out.data.size()));
  std::copy_n(data.begin(), out.length, out.data.begin());
  return out;
}

Command point() {
  return make(code::kPoint);
}
Command stream() {
  return make(code::kStream);
}
Command streamStop() {
  return make(code::kStreamStop);
}
Command run() {
  return make(code::kRun);
}
Command sleep() {
  return make(code::kSleep);
}
Command format(Format f) {
  return make(layoutOf(f).command);
}

Command reportRate(int divisor) {
  if (const auto c = reportRateCommand(divisor)) return make(*c);
  return changeByte(param::kReportRate, static_cast<std::uint8_t>(std::clamp(divisor, 1, 127)));
}

Command examine(std::uint8_t parameter) {
  const std::uint8_t data[] = {parameter};
  return make(code::kExamine, data);
}

Command change(std::uint8_t parameter, std::span<const std::uint8_t> data) {
  bytes::Bytes all{parameter};
  all.insert(all.end(), data.begin(), data.end());
  return make(code::kChange, all);
}

Command changeByte(std::uint8_t parameter, std::uint8_t value) {
  const std::uint8_t data[] = {value};
  return change(parameter, data);
}

Command changeWord(std::uint8_t parameter, std::int16_t value) {
  bytes::Bytes data;
  putPlainWord(data, value);
  return change(parameter, data);
}

Command setMeasurementRate(double hz) {
  return changeWord(param::kMeasurementRate,
                    static_cast<std::int16_t>(static_cast<std::uint16_t>(std::lround(hz * 256.0))));
}

Command autoConfig(std::uint8_t units) {
  return changeByte(param::kAutoConfig, units);
}
Command groupMode(bool on) {
  return changeByte(param::kGroupMode, on ? 1 : 0);
}

Command hemisphere(Hemisphere h) {
  const HemisphereInfo& info = hemisphereInfo(h);
  const std::uint8_t data[] = {info.axis, info.sign};
  return make(code::kHemisphere, data);
}

Command buttonMode(bool on) {
  const std::uint8_t data[] = {static_cast<std::uint8_t>(on ? 1 : 0)};
  return make(code::kButtonMode, data);
}
Command buttonRead() {
  return make(code::kButtonRead);
}
Command angleAlign1(const Angles& a) {
  return sinCos(code::kAngleAlign1, a);
}
Command angleAlign2(const Angles& a) {
  return withWords(code::kAngleAlign2,
                   {angleCount(a.azimuthDeg), angleCount(a.elevationDeg), angleCount(a.rollDeg)});
}
Command referenceFrame1(const Angles& a) {
  return sinCos(code::kReferenceFrame1, a);
}
Command referenceFrame2(const Angles& a) {
  return withWords(code::kReferenceFrame2,
                   {angleCount(a.azimuthDeg), angleCount(a.elevationDeg), angleCount(a.rollDeg)});
}
Command boresight() {
  return make(code::kBoresight);
}
Command boresightRemove() {
  return make(code::kBoresightRemove);
}

Command offset(const std::array<double, 3>& offsetIn, double fs) {
  return withWords(code::kOffset, {toCount(offsetIn[0], Quantity::Position, fs),
                                   toCount(offsetIn[1], Quantity::Position, fs),
                                   toCount(offsetIn[2], Quantity::Position, fs)});
}

Command metal(std::uint8_t flag, std::uint8_t data) {
  const std::uint8_t d[] = {flag, data};
  return make(code::kMetal, d);
}
Command metalError() {
  return make(code::kMetalError);
}

Command nextTransmitter(std::uint8_t fbbAddress, std::uint8_t transmitter) {
  const std::uint8_t d[] = {static_cast<std::uint8_t>((fbbAddress << 4) | (transmitter & 0x0F))};
  return make(code::kNextTransmitter, d);
}

Command fbbReset() {
  return make(code::kFbbReset);
}
Command sync(std::uint8_t type) {
  const std::uint8_t d[] = {type};
  return make(code::kSync, d);
}
Command xon() {
  return make(code::kXon);
}
Command xoff() {
  return make(code::kXoff);
}

}  // namespace cmd

std::string Command::describe() const {
  std::string s;
  if (address) s = "to bird " + std::to_string(*address) + ": ";
  if (const CommandInfo* info = commandInfo(code)) {
    s += info->name;
  } else {
    s += "undefined command 0x" + bytes::toHex(std::span<const std::uint8_t>(&code, 1));
  }
  if ((code == code::kExamine || code == code::kChange) && length > 0) {
    s += ' ' + std::to_string(data[0]);
    if (const ParamInfo* p = paramInfo(data[0])) {
      s += " (";
      s += p->name;
      s += ')';
    }
  }
  return s;
}

void encodePrefix(AddressingMode mode, std::uint8_t a, bytes::Bytes& out) {
  // §2.2
  if (mode == AddressingMode::SuperExpanded) {
    out.push_back(0xA0);
    out.push_back(a);
  } else if (a <= 15) {
    out.push_back(static_cast<std::uint8_t>(0xF0 + a));
  } else {
    out.push_back(static_cast<std::uint8_t>(0xE0 + (a - 16)));
  }
}

void encodeCommand(const Command& command, AddressingMode mode, bytes::Bytes& out) {
  if (command.address) encodePrefix(mode, *command.address, out);
  out.push_back(command.code);
  const auto payload = command.payload();
  out.insert(out.end(), payload.begin(), payload.end());
}

bytes::Bytes encodeCommand(const Command& command, AddressingMode mode) {
  bytes::Bytes out;
  encodeCommand(command, mode, out);
  return out;
}

std::optional<std::size_t> replyLength(const Command& command, AddressingMode mode,
                                       std::size_t recordBytes) {
  const CommandInfo* info = commandInfo(command.code);
  if (!info) return std::nullopt;
  switch (info->reply) {
    case ReplyKind::None:
      return 0;
    case ReplyKind::Record:
      return command.code == code::kPoint ? recordBytes : 0;
    case ReplyKind::OneByte:
      return 1;
    case ReplyKind::Sync:
      return command.length > 0 && command.data[0] == 255 ? 4 : 0;
    case ReplyKind::Parameter: {
      const ParamInfo* p = command.length > 0 ? paramInfo(command.data[0]) : nullptr;
      if (!p) return std::nullopt;
      return p->replyLength(mode);
    }
  }
  return std::nullopt;
}

// --- command parser ----------------------------------------------------------------

std::span<const CommandParser::Item> CommandParser::feed(bytes::ByteSpan bytes) {
  items_.clear();
  for (std::uint8_t b : bytes) push(b);
  return items_;
}

void CommandParser::reset() {
  state_ = State::Idle;
  current_ = {};
  need_ = 0;
  refused_ = false;
}

void CommandParser::finish(Issue issue) {
  items_.push_back(Item{current_, issue});
  current_ = {};
  state_ = State::Idle;
  need_ = 0;
  refused_ = false;
}

void CommandParser::push(std::uint8_t b) {
  switch (state_) {
    case State::SuperPrefix:
      // §2.2 super-expanded: A0 then the address byte.
      current_.address = b;
      state_ = State::Idle;
      return;
    case State::Data: {
      current_.data[current_.length++] = b;
      --need_;
      if (examineOrChange_ && current_.length == 1) {
        examineOrChange_ = false;
        const ParamInfo* p = paramInfo(b);
        if (!p) {
          finish(Issue::UnknownParameter);  // §2.1: error 6; following bytes are commands
          return;
        }
        if (current_.code == code::kChange) {
          if (p->changeData) {
            need_ = *p->changeData;
          } else {
            // §6.2 notes (UNCERTAIN): the manual's read-only parameters are
            // refused with error 6, but the data bytes CBIRD sends for them
            // are skipped so that they are not taken as commands.
            refused_ = true;
            need_ = p->cbirdChangeData.value_or(0);
          }
        }
      }
      if (need_ == 0) finish(refused_ ? Issue::ReadOnlyParameter : Issue::None);
      return;
    }
    case State::Idle:
      break;
  }

  // Command position. §2.2 prefixes first.
  const bool normalOrExpanded = mode_ != AddressingMode::SuperExpanded;
  if (normalOrExpanded && b >= 0xF1) {
    current_.address = static_cast<std::uint8_t>(b - 0xF0);
    return;
  }
  if (mode_ == AddressingMode::Expanded && b >= 0xE0 && b <= 0xEF) {
    current_.address = static_cast<std::uint8_t>(16 + (b - 0xE0));
    return;
  }
  if (mode_ == AddressingMode::SuperExpanded && b == 0xA0) {
    state_ = State::SuperPrefix;
    return;
  }
  const CommandInfo* info = commandInfo(b);
  current_.code = b;
  current_.length = 0;
  if (!info) {
    finish(Issue::UndefinedCommand);
    return;
  }
  examineOrChange_ = b == code::kExamine || b == code::kChange;
  need_ = info->dataBytes;
  if (need_ == 0) {
    finish(Issue::None);
  } else {
    state_ = State::Data;
  }
}

}  // namespace director::fob

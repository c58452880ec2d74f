// SPDX-License-Identifier: MIT
/// @file
/// @brief The host-side CyberGlove decoder: records and replies out of any
///        byte fragment, resynchronised after damage (codec.hpp, HostDecoder).
#include "drivers/cyberglove/codec.hpp"

#include <algorithm>
#include <charconv>

namespace director::glove {

// --- host decoder ------------------------------------------------------------------------------

namespace {

constexpr std::size_t kMaxTailPairs = 5;  // one per error code
constexpr std::size_t kMaxTextReply = 8192;
constexpr std::size_t kMaxAsciiReply = 1024;

}  // namespace

void HostDecoder::setRecordFormat(std::optional<RecordFormat> format) {
  if (format)
    format->sensors = static_cast<std::uint8_t>(std::min<std::size_t>(format->sensors, kMaskBits));
  format_ = format;
  fixed_ = 0;
  if (!format_) return;
  for (const FieldSpan& f : recordLayout(*format_)) {
    if (f.field == RecordField::ErrorTail) break;
    for (std::size_t i = 0; i < f.length; ++i) fieldAt_[f.offset + i] = f.field;
  }
  fixed_ = fixedLength(*format_);
}

void HostDecoder::feed(ByteSpan data, Instant at, std::vector<DecoderEvent>& out) {
  counters_.bytesIn += data.size();
  for (std::uint8_t b : data) {
    push(b, at, out);
    while (!replay_.empty()) {
      const auto [x, t] = replay_.back();
      replay_.pop_back();
      push(x, t, out);
    }
  }
}

void HostDecoder::push(std::uint8_t b, Instant at, std::vector<DecoderEvent>& out) {
  if (frame_ == Frame::None) {
    if (!begin(b)) {
      ++counters_.bytesDiscarded;
      return;
    }
    buf_.assign(1, b);
    at_.assign(1, at);
    if (frame_ == Frame::Ascii && b == kNul) complete(out);  // an empty ASCII reply
    return;
  }
  buf_.push_back(b);
  at_.push_back(at);
  switch (step(b)) {
    case Step::More:
      return;
    case Step::Done:
      complete(out);
      return;
    case Step::Invalid:
      fail(out);
      return;
  }
}

bool HostDecoder::begin(std::uint8_t b) {
  tailErrors_ = {};
  queryErrorCandidate_ = false;
  if (format_ && (b == static_cast<std::uint8_t>(RecordKind::Stream) ||
                  b == static_cast<std::uint8_t>(RecordKind::Poll))) {
    frame_ = Frame::Record;  // VT accepts either header (§4.1)
    return true;
  }
  if (b == kStop || b == kReinit || b == kReset) {
    frame_ = Frame::Control;
    return true;
  }
  switch (expect_.kind) {
    case Expectation::Kind::SetAck:
      if (b == expect_.letter) {
        frame_ = Frame::SetAck;
        return true;
      }
      if (b == kErrorLead) {
        frame_ = Frame::ErrorOnly;
        return true;
      }
      break;
    case Expectation::Kind::Query:
    case Expectation::Kind::QueryText:
      if (b == kQuery) {
        frame_ = expect_.kind == Expectation::Kind::Query ? Frame::Query : Frame::QueryText;
        return true;
      }
      if (b == kErrorLead) {
        frame_ = Frame::ErrorOnly;
        return true;
      }
      break;
    case Expectation::Kind::Control:
      if (b == kCaret) {
        frame_ = Frame::Control;
        return true;
      }
      break;
    case Expectation::Kind::Ascii:
      frame_ = Frame::Ascii;
      return true;
    case Expectation::Kind::None:
      break;
  }
  return false;
}

HostDecoder::Step HostDecoder::stepTail(std::uint8_t b, std::size_t tailStart) {
  // §4.5: after the fixed part, `00`, or `e c` pairs then `00`.
  const std::size_t rel = buf_.size() - 1 - tailStart;
  if (rel % 2 == 0) {
    if (b == kNul) return Step::Done;
    if (b == kErrorLead && rel / 2 < kMaxTailPairs) return Step::More;
    return Step::Invalid;
  }
  const auto code = errorCodeFromByte(b);
  if (!code) return Step::Invalid;
  tailErrors_.add(*code);
  return Step::More;
}

HostDecoder::Step HostDecoder::step(std::uint8_t b) {
  const std::size_t pos = buf_.size() - 1;
  switch (frame_) {
    case Frame::Record: {
      if (pos >= fixed_) return stepTail(b, fixed_);
      switch (fieldAt_[pos]) {
        case RecordField::Timestamp:
          // §4.3: the flag byte may be anything (bit 7 is documented but
          // VISTA never saw it); the four count bytes carry stand-ins, never 0.
          if (pos == fixed_ - kTimestampBytes - (format_->status ? 1 : 0)) return Step::More;
          return b != kNul ? Step::More : Step::Invalid;
        case RecordField::Sensors:
          if (b != kNul) return Step::More;
          // §4.5 / §12.3: a CGIU might send no sensor bytes when the glove is
          // unplugged: `G e g 00`. A full record has non-zero bytes here, so
          // header + `e c` pairs + NUL can only be that short form.
          if (pos >= 3 && (pos - 1) % 2 == 0) {
            bool pairs = true;
            for (std::size_t i = 1; i + 1 < pos && pairs; i += 2) {
              pairs = buf_[i] == kErrorLead && errorCodeFromByte(buf_[i + 1]).has_value();
            }
            if (pairs) {
              for (std::size_t i = 2; i < pos; i += 2) tailErrors_.add(*errorCodeFromByte(buf_[i]));
              bareErrorRecord_ = true;
              return Step::Done;
            }
          }
          return Step::Invalid;
        default:
          // §4.2 sensor bytes and the §4.4 status byte (bit 7 always set)
          // are never 0: a 0 here means the record is short.
          return b != kNul ? Step::More : Step::Invalid;
      }
    }
    case Frame::SetAck:
      return stepTail(b, 1);
    case Frame::ErrorOnly:
      return stepTail(b, 0);
    case Frame::Query: {
      if (pos == 1) return b == expect_.letter ? Step::More : Step::Invalid;
      const std::size_t end = 2 + expect_.payloadBytes;
      // `? X e c 00`: the query echoed, then an error (§2, PYSER's order).
      const bool errorForm = pos <= 4 && buf_[2] == kErrorLead &&
                             (pos < 3 || errorCodeFromByte(buf_[3]).has_value()) &&
                             (pos < 4 || buf_[4] == kNul);
      const bool payloadForm = pos < end || (pos == end && b == kNul);
      if (payloadForm && pos == end) {
        queryErrorCandidate_ = false;
        return Step::Done;
      }
      if (errorForm && pos == 4) {
        if (pos < end) {
          queryErrorCandidate_ = true;  // resolved at the payload's NUL or by expire()
          return Step::More;
        }
        return Step::Done;
      }
      if (payloadForm) return Step::More;
      if (errorForm) return Step::More;
      return Step::Invalid;
    }
    case Frame::QueryText:
      if (pos == 1) return b == expect_.letter ? Step::More : Step::Invalid;
      if (b == kNul) return Step::Done;
      return pos < kMaxTextReply ? Step::More : Step::Invalid;
    case Frame::Control: {
      const bool caret = buf_[0] == kCaret;
      if (caret && pos == 1) return isCaretLetter(b) ? Step::More : Step::Invalid;
      const std::size_t rel = pos - (caret ? 2 : 1);
      // §2.1: `03 00`, or `12 0D 0A 00` / `^ R 0D 0A 00`; either shape is
      // accepted for an expected reply. Unasked, only the long form counts
      // (a reset banner): `12 00` is two bytes random garbage spells too often.
      if (rel == 0) {
        if (b == kCr) return Step::More;
        return b == kNul && expect_.kind == Expectation::Kind::Control ? Step::Done : Step::Invalid;
      }
      if (rel == 1) return b == kLf ? Step::More : Step::Invalid;
      return b == kNul ? Step::Done : Step::Invalid;
    }
    case Frame::Ascii:
      if (b == kNul) return Step::Done;
      return pos < kMaxAsciiReply ? Step::More : Step::Invalid;
    case Frame::None:
      break;
  }
  return Step::Invalid;
}

void HostDecoder::complete(std::vector<DecoderEvent>& out) {
  counters_.bytesInFrames += buf_.size();
  const Instant first = at_.front();
  const Instant last = at_.back();
  if (frame_ == Frame::Record) {
    RecordEvent ev;
    Record& r = ev.record;
    r.kind = buf_[0] == 'G' ? RecordKind::Poll : RecordKind::Stream;
    const auto layout = recordLayout(bareErrorRecord_ ? RecordFormat{0, false, false} : *format_);
    r.count = static_cast<std::uint8_t>(layout[1].length);
    std::copy_n(buf_.begin() + static_cast<std::ptrdiff_t>(layout[1].offset), layout[1].length,
                r.values.begin());
    if (layout[2].length) r.timestamp = decodeTimestamp(buf_, layout[2].offset);
    if (layout[3].length) r.statusByte = buf_[layout[3].offset];
    r.errors = tailErrors_;
    ev.firstByte = first;
    ev.lastByte = last;
    ++counters_.records;
    if (!r.errors.empty()) ++counters_.recordsWithErrors;
    out.emplace_back(std::move(ev));
    clearFrame();
    return;
  }
  Reply reply;
  reply.firstByte = first;
  reply.lastByte = last;
  switch (frame_) {
    case Frame::SetAck:
      reply.kind = ReplyKind::SetAck;
      reply.letter = buf_[0];
      reply.errors = tailErrors_;
      break;
    case Frame::ErrorOnly:
      reply.kind = expect_.kind == Expectation::Kind::SetAck ? ReplyKind::SetAck : ReplyKind::Query;
      reply.letter = 0;
      reply.errors = tailErrors_;
      break;
    case Frame::Query:
      reply.kind = ReplyKind::Query;
      reply.letter = buf_[1];
      if (!queryErrorCandidate_ && buf_.size() == 3 + expect_.payloadBytes) {
        reply.payload.assign(buf_.begin() + 2, buf_.end() - 1);
      } else {
        reply.errors.add(*errorCodeFromByte(buf_[3]));
      }
      break;
    case Frame::QueryText: {
      reply.kind = ReplyKind::Query;
      reply.letter = buf_[1];
      reply.payload.assign(buf_.begin() + 2, buf_.end() - 1);
      const auto code = reply.payload.size() == 2 && reply.payload[0] == kErrorLead
                            ? errorCodeFromByte(reply.payload[1])
                            : std::nullopt;
      if (code) {
        reply.errors.add(*code);
        reply.payload.clear();
      }
      break;
    }
    case Frame::Control:
      reply.kind = ReplyKind::Control;
      reply.caret = buf_[0] == kCaret;
      reply.letter = reply.caret ? buf_[1] : buf_[0];
      reply.solicited = expect_.kind == Expectation::Kind::Control;
      break;
    case Frame::Ascii: {
      reply.kind = ReplyKind::Ascii;
      reply.payload.assign(buf_.begin(), buf_.end() - 1);
      // An error after the echo: `... e ? 00` (CR LF around it tolerated).
      std::size_t end = reply.payload.size();
      while (end > 0 && (reply.payload[end - 1] == kCr || reply.payload[end - 1] == kLf)) --end;
      if (end >= 2 && reply.payload[end - 2] == kErrorLead) {
        if (const auto code = errorCodeFromByte(reply.payload[end - 1])) reply.errors.add(*code);
      }
      break;
    }
    case Frame::Record:
    case Frame::None:
      break;
  }
  ++counters_.replies;
  if (reply.kind == ReplyKind::Control && !reply.solicited) {
    ++counters_.unsolicited;
  } else {
    expect_ = Expectation::none();
  }
  out.emplace_back(std::move(reply));
  clearFrame();
}

void HostDecoder::emitQueryError(std::vector<DecoderEvent>& out) {
  // Take the first five bytes as `? X e c 00` and rescan the rest.
  Bytes rest(buf_.begin() + 5, buf_.end());
  std::vector<Instant> restAt(at_.begin() + 5, at_.end());
  buf_.resize(5);
  at_.resize(5);
  complete(out);  // queryErrorCandidate_ is still set: complete() reads the error form
  for (std::size_t i = rest.size(); i-- > 0;) replay_.emplace_back(rest[i], restAt[i]);
}

void HostDecoder::fail(std::vector<DecoderEvent>& out) {
  if (frame_ == Frame::Query && queryErrorCandidate_) {
    emitQueryError(out);
    return;
  }
  ++counters_.resyncs;
  ++counters_.bytesDiscarded;  // the false header
  for (std::size_t i = buf_.size(); i-- > 1;) replay_.emplace_back(buf_[i], at_[i]);
  clearFrame();
}

void HostDecoder::expire(std::vector<DecoderEvent>& out) {
  if (frame_ == Frame::Query && queryErrorCandidate_) {
    emitQueryError(out);
    while (!replay_.empty()) {
      const auto [x, t] = replay_.back();
      replay_.pop_back();
      push(x, t, out);
    }
  }
  if (frame_ != Frame::None) {
    counters_.bytesDiscarded += buf_.size();
    clearFrame();
  }
}

void HostDecoder::reset() {
  if (frame_ != Frame::None) counters_.bytesDiscarded += buf_.size();
  clearFrame();
  replay_.clear();
  expect_ = Expectation::none();
}

void HostDecoder::clearFrame() {
  frame_ = Frame::None;
  buf_.clear();
  at_.clear();
  tailErrors_ = {};
  queryErrorCandidate_ = false;
  bareErrorRecord_ = false;
}

}  // namespace director::glove

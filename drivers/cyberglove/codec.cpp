// SPDX-License-Identifier: MIT
#include "drivers/cyberglove/codec.hpp"

#include <algorithm>
#include <charconv>

namespace director::glove {

// --- record layout -----------------------------------------------------------------------

std::array<FieldSpan, 6> recordLayout(const RecordFormat& format, int errorPairs) {
  const std::size_t n = std::min<std::size_t>(format.sensors, kMaskBits);
  std::array<FieldSpan, 6> t{};
  std::size_t at = 0;
  auto add = [&](std::size_t i, RecordField f, std::size_t len) {
    t[i] = {f, at, len};
    at += len;
  };
  add(0, RecordField::Header, 1);
  add(1, RecordField::Sensors, n);
  add(2, RecordField::Timestamp, format.timestamp ? kTimestampBytes : 0);
  add(3, RecordField::Status, format.status ? 1 : 0);
  add(4, RecordField::ErrorTail, 2 * static_cast<std::size_t>(errorPairs < 0 ? 0 : errorPairs));
  add(5, RecordField::Terminator, 1);
  return t;
}

std::size_t fixedLength(const RecordFormat& format) {
  const auto t = recordLayout(format);
  return t[4].offset;
}

std::size_t recordLength(const RecordFormat& format, ErrorSet errors) {
  const auto t = recordLayout(format, errors.count());
  return t[5].offset + 1;
}

void encodeRecord(const Record& record, Bytes& out) {
  const RecordFormat format = record.format();
  const auto layout = recordLayout(format, record.errors.count());
  const std::size_t base = out.size();
  out.resize(base + layout[5].offset + 1, 0);
  std::uint8_t* p = out.data() + base;
  for (const FieldSpan& f : layout) {
    if (f.length == 0) continue;
    switch (f.field) {
      case RecordField::Header:
        p[f.offset] = static_cast<std::uint8_t>(record.kind);
        break;
      case RecordField::Sensors:
        std::copy_n(record.values.begin(), f.length, p + f.offset);
        break;
      case RecordField::Timestamp: {
        const auto ts = encodeTimestamp(*record.timestamp);
        std::copy(ts.begin(), ts.end(), p + f.offset);
        break;
      }
      case RecordField::Status:
        p[f.offset] = *record.statusByte;
        break;
      case RecordField::ErrorTail: {
        std::size_t i = f.offset;
        for (const auto& code : record.errors.ordered()) {
          if (!code) break;
          p[i++] = kErrorLead;
          p[i++] = static_cast<std::uint8_t>(*code);
        }
        break;
      }
      case RecordField::Terminator:
        p[f.offset] = kNul;
        break;
    }
  }
}

Bytes encodeRecord(const Record& record) {
  Bytes out;
  encodeRecord(record, out);
  return out;
}

// --- host → device --------------------------------------------------------------------------

Bytes encodePoll() {
  return {'G'};
}
Bytes encodeStream() {
  return {'S'};
}
Bytes encodeControl(std::uint8_t ctl) {
  return {ctl};
}
Bytes encodeQuery(std::uint8_t letter) {
  return {kQuery, letter};
}

Bytes encodeSet(std::uint8_t letter, ByteSpan args) {
  Bytes out;
  out.reserve(1 + args.size());
  out.push_back(letter);
  out.insert(out.end(), args.begin(), args.end());
  return out;
}

Bytes encodeSetBool(std::uint8_t letter, bool on) {
  return {letter, static_cast<std::uint8_t>(on ? 1 : 0)};
}

Bytes encodeSetMask(std::uint32_t mask) {
  const auto b = maskToBytes(mask);
  return encodeSet('M', b);
}

Bytes encodeSetCount(std::uint8_t n) {
  return {'N', n};
}

Bytes encodeSetPeriod(SamplePeriod period) {
  const auto b = period.toBytes();
  return encodeSet('T', b);
}

Bytes encodeSetFlags(std::uint32_t flags) {
  const auto b = maskToBytes(flags);  // same 3-byte, byte0-first layout (§3.3)
  return encodeSet('P', b);
}

namespace {

void appendDecimal(Bytes& out, long v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.insert(out.end(), buf, r.ptr);
}

std::uint8_t asciiLetterOf(std::uint8_t letter) {
  const CommandSpec* spec = findCommand(letter);
  if (spec && spec->ascii) return spec->ascii;
  return (letter >= 'A' && letter <= 'Z') ? static_cast<std::uint8_t>(letter - 'A' + 'a') : letter;
}

}  // namespace

Bytes encodeAsciiSet(std::uint8_t letter, std::span<const long> args) {
  Bytes out{asciiLetterOf(letter)};
  for (long a : args) {
    out.push_back(' ');
    appendDecimal(out, a);
  }
  out.push_back(kCr);
  return out;
}

Bytes encodeAsciiQuery(std::uint8_t letter) {
  return {asciiLetterOf(letter), ' ', '?', kCr};
}

// --- device → host -------------------------------------------------------------------------

Bytes encodeSetAck(std::uint8_t letter) {
  return {letter, kNul};
}

Bytes encodeSetError(std::uint8_t letter, ErrorCode code) {
  return {letter, kErrorLead, static_cast<std::uint8_t>(code), kNul};
}

Bytes encodeUnknownCommand() {
  return encodeError(ErrorCode::UnknownCommand);
}

Bytes encodeError(ErrorCode code) {
  return {kErrorLead, static_cast<std::uint8_t>(code), kNul};
}

Bytes encodeQueryReply(std::uint8_t letter, ByteSpan payload) {
  Bytes out{kQuery, letter};
  out.insert(out.end(), payload.begin(), payload.end());
  out.push_back(kNul);
  return out;
}

Bytes encodeControlReply(std::uint8_t ctl) {
  if (ctl == kStop) return {kStop, kNul};
  return {ctl, kCr, kLf, kNul};
}

Bytes encodeCaretReply(std::uint8_t letter) {
  return {kCaret, letter, kCr, kLf, kNul};
}

// --- ASCII dialect ----------------------------------------------------------------------------

Bytes encodeAsciiRecord(const Record& record) {
  Bytes out{static_cast<std::uint8_t>(record.kind == RecordKind::Poll ? 'g' : 's')};
  for (std::uint8_t v : record.sensorValues()) {
    out.push_back(' ');
    appendDecimal(out, v);
  }
  if (record.timestamp) {
    out.push_back(' ');
    appendDecimal(out, static_cast<long>(*record.timestamp));
  }
  if (record.statusByte) {
    out.push_back(' ');
    appendDecimal(out, *record.statusByte);
  }
  for (const auto& code : record.errors.ordered()) {
    if (!code) break;
    out.push_back(' ');
    out.push_back(kErrorLead);
    out.push_back(static_cast<std::uint8_t>(*code));
  }
  out.push_back(kCr);
  out.push_back(kLf);
  out.push_back(kNul);
  return out;
}

namespace {

std::vector<std::string_view> splitSpaces(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && s[i] == ' ') ++i;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ') ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

std::optional<unsigned long> parseUnsigned(std::string_view t, unsigned long max) {
  if (t.empty()) return std::nullopt;
  unsigned long v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc{} || r.ptr != t.data() + t.size() || v > max) return std::nullopt;
  return v;
}

}  // namespace

std::optional<Record> parseAsciiRecord(std::string_view text, const RecordFormat& format) {
  while (!text.empty() && (text.back() == '\0' || text.back() == '\r' || text.back() == '\n')) {
    text.remove_suffix(1);
  }
  const auto tokens = splitSpaces(text);
  if (tokens.empty() || tokens[0].size() != 1) return std::nullopt;
  Record r;
  if (tokens[0][0] == 'g') {
    r.kind = RecordKind::Poll;
  } else if (tokens[0][0] == 's') {
    r.kind = RecordKind::Stream;
  } else {
    return std::nullopt;
  }
  const std::size_t n = std::min<std::size_t>(format.sensors, kMaskBits);
  std::size_t i = 1;
  if (tokens.size() < 1 + n + (format.timestamp ? 1 : 0) + (format.status ? 1 : 0)) {
    return std::nullopt;
  }
  r.count = static_cast<std::uint8_t>(n);
  for (std::size_t k = 0; k < n; ++k, ++i) {
    const auto v = parseUnsigned(tokens[i], 255);
    if (!v || *v == 0) return std::nullopt;
    r.values[k] = static_cast<std::uint8_t>(*v);
  }
  if (format.timestamp) {
    const auto v = parseUnsigned(tokens[i++], 0xFFFFFFFFul);
    if (!v) return std::nullopt;
    r.timestamp = static_cast<std::uint32_t>(*v);
  }
  if (format.status) {
    const auto v = parseUnsigned(tokens[i++], 255);
    if (!v || *v == 0) return std::nullopt;
    r.statusByte = static_cast<std::uint8_t>(*v);
  }
  for (; i < tokens.size(); ++i) {
    if (tokens[i].size() != 2 || tokens[i][0] != 'e') return std::nullopt;
    const auto code = errorCodeFromByte(static_cast<std::uint8_t>(tokens[i][1]));
    if (!code) return std::nullopt;
    r.errors.add(*code);
  }
  return r;
}

AsciiParse parseAsciiLine(std::string_view line) {
  AsciiParse result;
  if (line.empty()) return result;
  AsciiCommand cmd;
  cmd.letter = static_cast<std::uint8_t>(line[0]);
  std::string_view rest = line.substr(1);
  auto tokens = splitSpaces(rest);
  std::size_t i = 0;
  // `c o 3 120`, `co 3 120` (PYSER's `CO idx val`), `c a v...`.
  if (cmd.letter == 'c' && !tokens.empty() && tokens[0] != "?") {
    std::string_view first = tokens[0];
    const char sub = first[0];
    if (sub == 'o' || sub == 'O' || sub == 'g' || sub == 'G' || sub == 'a' || sub == 'A') {
      cmd.sub = static_cast<std::uint8_t>(sub >= 'a' ? sub - 'a' + 'A' : sub);
      if (first.size() > 1) {
        tokens[0] = first.substr(1);
      } else {
        ++i;
      }
    }
  }
  if (i < tokens.size() && tokens[i] == "?") {
    cmd.query = true;
    if (i + 1 != tokens.size()) {
      result.error = ErrorCode::BadNumber;
      return result;
    }
    result.command = std::move(cmd);
    return result;
  }
  for (; i < tokens.size(); ++i) {
    const auto v = parseUnsigned(tokens[i], 65535);
    if (!v || cmd.args.size() >= 48) {
      result.error = ErrorCode::BadNumber;
      return result;
    }
    cmd.args.push_back(static_cast<long>(*v));
  }
  result.command = std::move(cmd);
  return result;
}

Bytes encodeAsciiValues(std::span<const long> values) {
  Bytes out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out.push_back(' ');
    appendDecimal(out, values[i]);
  }
  out.push_back(kCr);
  out.push_back(kLf);
  out.push_back(kNul);
  return out;
}

// --- host decoder ------------------------------------------------------------------------------

namespace {

constexpr std::size_t kMaxTailPairs = 5;  // one per error code
constexpr std::size_t kMaxTextReply = 8192;
constexpr std::size_t kMaxAsciiReply = 1024;

bool isCaretLetter(std::uint8_t b) {
  return b == 'R' || b == 'r' || b == 'I' || b == 'i' || b == 'C' || b == 'c';
}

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

// --- device-side command decoder ---------------------------------------------------------------

void CommandDecoder::reset() {
  state_ = State::Idle;
  pending_ = {};
  argsWanted_ = 0;
}

void CommandDecoder::finishArgsIfComplete(std::vector<HostCommand>& out) {
  const CommandSpec& spec = *pending_.spec;
  const std::size_t have = pending_.args.size();
  if (have == 1) {
    if (spec.args == ArgShape::Calibration) {
      // §3.4: `C A` offsets[N] gains[N]; `C O idx val`; `C G idx val`.
      const std::uint8_t sub = pending_.args[0];
      argsWanted_ = sub == 'A' ? 1 + 2 * sensors_ : (sub == 'O' || sub == 'G') ? 3 : 1;
    } else if (spec.args == ArgShape::Actuators) {
      // §3.2: n then n × (index, value), or 255 then 6 values.
      const std::uint8_t n = pending_.args[0];
      argsWanted_ = n == 255 ? 7 : 1 + 2 * static_cast<std::size_t>(n);
    }
  }
  if (have < argsWanted_) return;
  out.push_back(std::move(pending_));
  reset();
}

void CommandDecoder::feed(std::uint8_t b, std::vector<HostCommand>& out) {
  using K = HostCommand::Kind;
  switch (state_) {
    case State::Idle: {
      if (b == kStop || b == kReinit || b == kReset) {
        out.push_back({K::Control, b});
        return;
      }
      if (b == kQuery) {
        state_ = State::QueryLetter;
        return;
      }
      if (b == kCaret) {
        state_ = State::CaretLetter;
        return;
      }
      if (b == 'G') {
        out.push_back({K::Poll, b});
        return;
      }
      if (b == 'S') {
        out.push_back({K::Stream, b});
        return;
      }
      if (b == 'g') {
        out.push_back({K::AsciiPoll, b});
        return;
      }
      if (b == 's') {
        out.push_back({K::AsciiStream, b});
        return;
      }
      // Line ends, spaces and NULs between commands mean nothing.
      if (b == kCr || b == kLf || b == ' ' || b == kNul) return;
      const CommandSpec* spec = findCommand(b);
      if (spec && spec->role == CommandRole::Set) {
        pending_ = {K::Set, b, {}, {}, spec};
        argsWanted_ = spec->args == ArgShape::Fixed ? spec->argBytes : 1;
        state_ = State::Args;
        return;
      }
      if (b >= 'a' && b <= 'z') {
        // §2: a lower-case letter starts an ASCII command line, echoed
        // character by character until the CR.
        state_ = State::AsciiLine;
        pending_ = {K::AsciiLine, b};
        pending_.line.assign(1, static_cast<char>(b));
        out.push_back({K::Echo, b});
        return;
      }
      out.push_back({K::Unknown, b});
      return;
    }
    case State::Args:
      pending_.args.push_back(b);
      finishArgsIfComplete(out);
      return;
    case State::QueryLetter:
      out.push_back({K::Query, b, {}, {}, findCommand(b)});
      state_ = State::Idle;
      return;
    case State::CaretLetter:
      state_ = State::Idle;
      if (isCaretLetter(b)) {
        out.push_back({K::Caret, b});
        return;
      }
      out.push_back({K::Unknown, kCaret});
      feed(b, out);
      return;
    case State::AsciiLine:
      if (b == kStop) {
        reset();  // §2.1: Ctrl-C aborts the current command
        out.push_back({K::Control, b});
        return;
      }
      if (b == kCr) {
        out.push_back({K::Echo, kCr});
        out.push_back({K::Echo, kLf});
        HostCommand line = std::move(pending_);
        reset();
        out.push_back(std::move(line));
        return;
      }
      if (pending_.line.size() >= kMaxAsciiLine) {
        reset();
        out.push_back({K::LineTooLong, b});
        return;
      }
      pending_.line.push_back(static_cast<char>(b));
      out.push_back({K::Echo, b});
      return;
  }
}

}  // namespace director::glove

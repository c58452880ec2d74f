// SPDX-License-Identifier: MIT
/// @file
/// @brief The CyberGlove codec's tables and encoders: record layouts,
///        host commands, device replies and the ASCII dialect (codec.hpp).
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

}  // namespace director::glove

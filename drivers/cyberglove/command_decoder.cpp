// SPDX-License-Identifier: MIT
/// @file
/// @brief The device-side CyberGlove command decoder: host bytes to
///        commands, binary and ASCII (codec.hpp, CommandDecoder).
#include "drivers/cyberglove/codec.hpp"

#include <algorithm>
#include <charconv>

namespace director::glove {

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

// SPDX-License-Identifier: MIT
/// @file
/// @brief The RFC 2217 codec: each command's value length and name, encoding and parsing
///        COM-PORT-OPTION messages, which answer accepts which request, and the client's and access
///        server's Telnet policies (rfc2217.hpp).
#include "core/link/rfc2217.hpp"

#include <algorithm>
#include <array>

namespace director::link::rfc2217 {
namespace {

using telnet::kBinary;
using telnet::kComPortOption;
using telnet::kSuppressGoAhead;
using telnet::Side;

/// The value length each command carries (§2-§5); -1: any (SIGNATURE).
int valueLength(Command c) {
  switch (c) {
    case Command::Signature:
      return -1;
    case Command::SetBaudRate:
      return 4;
    case Command::FlowControlSuspend:
    case Command::FlowControlResume:
      return 0;
    default:
      return 1;
  }
}

telnet::Endpoint::Policy clientPolicy() {
  telnet::Endpoint::Policy p;
  p.local[kBinary] = p.remote[kBinary] = true;
  p.local[kSuppressGoAhead] = p.remote[kSuppressGoAhead] = true;
  p.local[kComPortOption] = true;  // the client WILLs COM-PORT-OPTION (§1)
  return p;
}

telnet::Endpoint::Policy serverPolicy() {
  telnet::Endpoint::Policy p;
  p.local[kBinary] = p.remote[kBinary] = true;
  p.local[kSuppressGoAhead] = p.remote[kSuppressGoAhead] = true;
  p.remote[kComPortOption] = true;  // the server DOes it (§1)
  return p;
}

Message simple(Command c, std::uint8_t value) {
  return Message{c, false, {value}};
}

/// Whether `answer` says the server now uses what `request` asked for.
bool accepts(const Message& request, const Message& answer) {
  if (request.command == Command::Signature) return true;
  const std::vector<std::uint8_t>& asked = request.value;
  switch (request.command) {
    case Command::SetBaudRate:
      if (baudOf(asked) == 0U) return true;  // a query: any answer is the value in use
      break;
    case Command::SetDataSize:
    case Command::SetParity:
    case Command::SetStopSize:
      if (!asked.empty() && asked[0] == 0) return true;
      break;
    case Command::SetControl:
      if (!asked.empty() && isControlQuery(asked[0])) return true;
      break;
    default:
      break;
  }
  return answer.value == asked;
}

/// Whether `answer` (from the server) goes with `request`.
bool answers(const Message& request, const Message& answer) {
  if (request.command != answer.command) return false;
  if (request.command != Command::SetControl) return true;
  if (request.value.empty() || answer.value.empty()) return false;
  return controlGroup(request.value[0]) == controlGroup(answer.value[0]);
}

}  // namespace

std::string_view commandName(Command command) {
  static constexpr std::array<std::string_view, kLastCommand + 1> kNames = {
      "SIGNATURE",           "SET-BAUDRATE",       "SET-DATASIZE",       "SET-PARITY",
      "SET-STOPSIZE",        "SET-CONTROL",        "NOTIFY-LINESTATE",   "NOTIFY-MODEMSTATE",
      "FLOWCONTROL-SUSPEND", "FLOWCONTROL-RESUME", "SET-LINESTATE-MASK", "SET-MODEMSTATE-MASK",
      "PURGE-DATA"};
  const auto i = static_cast<std::size_t>(command);
  return i < kNames.size() ? kNames[i] : std::string_view("?");
}

std::optional<ControlGroup> controlGroup(std::uint8_t value) {
  using namespace control;
  if (value <= kFlowHardware || value == kFlowDcd || value == kFlowDsr)
    return ControlGroup::OutboundFlow;
  if (value <= kBreakOff) return ControlGroup::Break;
  if (value <= kDtrOff) return ControlGroup::Dtr;
  if (value <= kRtsOff) return ControlGroup::Rts;
  if (value <= kInboundHardware || value == kInboundFlowDtr) return ControlGroup::InboundFlow;
  return std::nullopt;
}

bool isControlQuery(std::uint8_t value) {
  using namespace control;
  return value == kRequestFlow || value == kRequestBreak || value == kRequestDtr ||
         value == kRequestRts || value == kRequestInboundFlow;
}

std::optional<Message> parseMessage(std::span<const std::uint8_t> parameters, std::string* why) {
  auto fail = [&](std::string reason) -> std::optional<Message> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  if (parameters.empty()) return fail("an empty COM-PORT-OPTION subnegotiation");
  Message m;
  std::uint8_t code = parameters[0];
  if (code >= kServerOffset) {
    m.fromServer = true;
    code = static_cast<std::uint8_t>(code - kServerOffset);
  }
  if (code > kLastCommand) {
    return fail("unknown COM-PORT-OPTION command " + std::to_string(parameters[0]));
  }
  m.command = static_cast<Command>(code);
  m.value.assign(parameters.begin() + 1, parameters.end());
  const int length = valueLength(m.command);
  // A longer value than the command's is tolerated (pySerial notes sredird
  // sending a baud in 8 bytes); the value is its first bytes.
  if (length >= 0 && m.value.size() < static_cast<std::size_t>(length)) {
    return fail(std::string(commandName(m.command)) + " with a " + std::to_string(m.value.size()) +
                "-byte value (expected " + std::to_string(length) + ")");
  }
  if (length >= 0) m.value.resize(static_cast<std::size_t>(length));
  return m;
}

void appendMessage(std::vector<std::uint8_t>& wire, const Message& message) {
  std::vector<std::uint8_t> parameters;
  parameters.reserve(message.value.size() + 1);
  parameters.push_back(static_cast<std::uint8_t>(static_cast<std::uint8_t>(message.command) +
                                                 (message.fromServer ? kServerOffset : 0)));
  parameters.insert(parameters.end(), message.value.begin(), message.value.end());
  telnet::appendSubnegotiation(wire, kComPortOption, parameters);
}

std::string describe(const Message& m) {
  std::string text(commandName(m.command));
  const std::uint8_t v = m.value.empty() ? 0 : m.value[0];
  switch (m.command) {
    case Command::Signature:
      return text + (m.value.empty() ? " (query)"
                                     : " '" + std::string(m.value.begin(), m.value.end()) + "'");
    case Command::SetBaudRate: {
      const auto baud = baudOf(m.value).value_or(0);
      return text + (baud == 0 ? " (query)" : " " + std::to_string(baud));
    }
    case Command::SetDataSize:
      return text + (v == 0 ? " (query)" : " " + std::to_string(v));
    case Command::SetParity: {
      static constexpr std::array<std::string_view, 6> kNames = {"(query)", "none", "odd",
                                                                 "even",    "mark", "space"};
      return text + " " + (v < kNames.size() ? std::string(kNames[v]) : std::to_string(v));
    }
    case Command::SetStopSize:
      return text + " " + (v == 0 ? std::string("(query)") : v == 3 ? "1.5" : std::to_string(v));
    case Command::SetControl: {
      static constexpr std::array<std::string_view, 20> kNames = {"flow control (query)",
                                                                  "no flow control",
                                                                  "XON/XOFF flow control",
                                                                  "hardware flow control",
                                                                  "BREAK (query)",
                                                                  "BREAK ON",
                                                                  "BREAK OFF",
                                                                  "DTR (query)",
                                                                  "DTR ON",
                                                                  "DTR OFF",
                                                                  "RTS (query)",
                                                                  "RTS ON",
                                                                  "RTS OFF",
                                                                  "inbound flow control (query)",
                                                                  "no inbound flow control",
                                                                  "inbound XON/XOFF",
                                                                  "inbound hardware flow control",
                                                                  "DCD flow control",
                                                                  "DTR flow control",
                                                                  "DSR flow control"};
      return text + " " + (v < kNames.size() ? std::string(kNames[v]) : std::to_string(v));
    }
    case Command::PurgeData: {
      static constexpr std::array<std::string_view, 4> kNames = {"?", "receive buffer",
                                                                 "transmit buffer", "both buffers"};
      return text + " " + (v < kNames.size() ? std::string(kNames[v]) : std::to_string(v));
    }
    case Command::FlowControlSuspend:
    case Command::FlowControlResume:
      return text;
    default: {
      static constexpr char kHex[] = "0123456789abcdef";
      return text + " 0x" + kHex[v >> 4] + kHex[v & 15];
    }
  }
}

Message setBaudRate(std::uint32_t baud) {
  return Message{Command::SetBaudRate,
                 false,
                 {static_cast<std::uint8_t>(baud >> 24), static_cast<std::uint8_t>(baud >> 16),
                  static_cast<std::uint8_t>(baud >> 8), static_cast<std::uint8_t>(baud)}};
}
Message setDataSize(std::uint8_t bits) {
  return simple(Command::SetDataSize, bits);
}
Message setParity(Parity parity) {
  return simple(Command::SetParity, parityValue(parity));
}
Message setStopSize(std::uint8_t stopBits) {
  return simple(Command::SetStopSize, stopBits);
}
Message setControl(std::uint8_t value) {
  return simple(Command::SetControl, value);
}
Message purgeData(std::uint8_t which) {
  return simple(Command::PurgeData, which);
}
Message setLineStateMask(std::uint8_t mask) {
  return simple(Command::SetLineStateMask, mask);
}
Message setModemStateMask(std::uint8_t mask) {
  return simple(Command::SetModemStateMask, mask);
}

Message answer(Command command, std::vector<std::uint8_t> value) {
  return Message{command, true, std::move(value)};
}

std::optional<std::uint32_t> baudOf(std::span<const std::uint8_t> value) {
  if (value.size() < 4) return std::nullopt;
  return (static_cast<std::uint32_t>(value[0]) << 24) |
         (static_cast<std::uint32_t>(value[1]) << 16) |
         (static_cast<std::uint32_t>(value[2]) << 8) | value[3];
}

std::optional<Parity> parityOf(std::uint8_t value) {
  switch (value) {
    case 1:
      return Parity::None;
    case 2:
      return Parity::Odd;
    case 3:
      return Parity::Even;
    default:
      return std::nullopt;
  }
}

std::uint8_t parityValue(Parity parity) {
  switch (parity) {
    case Parity::None:
      return 1;
    case Parity::Odd:
      return 2;
    case Parity::Even:
      return 3;
  }
  return 1;
}

std::optional<std::uint8_t> stopBitsOf(std::uint8_t value) {
  if (value == 1 || value == 2) return value;
  return std::nullopt;
}

ModemStatus modemStatusOf(std::uint8_t state) {
  return ModemStatus{(state & modemstate::kCts) != 0, (state & modemstate::kDsr) != 0,
                     (state & modemstate::kCarrierDetect) != 0,
                     (state & modemstate::kRingIndicator) != 0};
}

std::uint8_t modemStateByte(const ModemStatus& now, const ModemStatus& before) {
  std::uint8_t b = 0;
  if (now.dcd) b |= modemstate::kCarrierDetect;
  if (now.ri) b |= modemstate::kRingIndicator;
  if (now.dsr) b |= modemstate::kDsr;
  if (now.cts) b |= modemstate::kCts;
  if (now.dcd != before.dcd) b |= modemstate::kDeltaCarrierDetect;
  if (before.ri && !now.ri) b |= modemstate::kTrailingEdgeRing;
  if (now.dsr != before.dsr) b |= modemstate::kDeltaDsr;
  if (now.cts != before.cts) b |= modemstate::kDeltaCts;
  return b;
}

std::vector<Message> lineRequests(const LineSettings& line) {
  return {setBaudRate(line.baud), setDataSize(line.dataBits), setParity(line.parity),
          setStopSize(line.stopBits)};
}

bool applyAnswer(const Message& a, LineSettings& line) {
  if (a.value.empty()) return false;
  switch (a.command) {
    case Command::SetBaudRate: {
      const auto baud = baudOf(a.value);
      if (!baud || *baud == 0) return false;
      line.baud = *baud;
      return true;
    }
    case Command::SetDataSize:
      if (a.value[0] < 5 || a.value[0] > 8) return false;
      line.dataBits = a.value[0];
      return true;
    case Command::SetParity: {
      const auto p = parityOf(a.value[0]);
      if (!p) return false;
      line.parity = *p;
      return true;
    }
    case Command::SetStopSize: {
      const auto s = stopBitsOf(a.value[0]);
      if (!s) return false;
      line.stopBits = *s;
      return true;
    }
    default:
      return false;
  }
}

// --- client ---------------------------------------------------------------

ClientProtocol::ClientProtocol(std::string signature)
    : telnet_(clientPolicy()), signature_(std::move(signature)) {}

void ClientProtocol::open(std::vector<std::uint8_t>& wire) {
  telnet_.request(Side::Local, kComPortOption, true, wire);
  telnet_.request(Side::Remote, kBinary, true, wire);
  telnet_.request(Side::Local, kBinary, true, wire);
  telnet_.request(Side::Remote, kSuppressGoAhead, true, wire);
  telnet_.request(Side::Local, kSuppressGoAhead, true, wire);
}

std::uint64_t ClientProtocol::send(const Message& request, std::vector<std::uint8_t>& wire) {
  Message m = request;
  m.fromServer = false;
  appendMessage(wire, m);
  ++counters_.requests;
  const std::uint64_t id = nextId_++;
  pending_.push_back(Pending{id, std::move(m)});
  return id;
}

void ClientProtocol::sendUnawaited(const Message& message, std::vector<std::uint8_t>& wire) {
  Message m = message;
  m.fromServer = false;
  appendMessage(wire, m);
  ++counters_.requests;
}

bool ClientProtocol::isPending(std::uint64_t id) const {
  return std::any_of(pending_.begin(), pending_.end(),
                     [id](const Pending& p) { return p.id == id; });
}

void ClientProtocol::abandon(std::uint64_t id) {
  const auto it =
      std::find_if(pending_.begin(), pending_.end(), [id](const Pending& p) { return p.id == id; });
  if (it == pending_.end()) return;
  pending_.erase(it);
  ++counters_.abandoned;
}

void ClientProtocol::receive(std::span<const std::uint8_t> bytes, std::vector<Event>& events,
                             std::vector<std::uint8_t>& wire) {
  scratch_.clear();
  telnet_.receive(bytes, scratch_, wire);
  for (telnet::Event& t : scratch_) {
    switch (t.kind) {
      case telnet::Event::Kind::Data: {
        Event e;
        e.kind = Event::Kind::Data;
        e.bytes = std::move(t.bytes);
        events.push_back(std::move(e));
        break;
      }
      case telnet::Event::Kind::Subnegotiation:
        if (t.option == kComPortOption) onComPortMessage(t.bytes, events, wire);
        break;
      case telnet::Event::Kind::OptionChanged:
        if (t.option == kComPortOption && t.side == Side::Local) {
          const ComPortState now = t.enabled ? ComPortState::Agreed : ComPortState::Refused;
          if (now != comPort_) {
            comPort_ = now;
            Event e;
            e.kind = t.enabled ? Event::Kind::ComPortAgreed : Event::Kind::ComPortRefused;
            events.push_back(std::move(e));
          }
        }
        break;
      case telnet::Event::Kind::Command:
        break;  // NOP, AYT, BRK, DM carry nothing for a data path
    }
  }
}

void ClientProtocol::onComPortMessage(std::span<const std::uint8_t> parameters,
                                      std::vector<Event>& events, std::vector<std::uint8_t>& wire) {
  std::string why;
  auto parsed = parseMessage(parameters, &why);
  if (!parsed || !parsed->fromServer) {
    ++counters_.malformed;
    Event e;
    e.kind = Event::Kind::Malformed;
    e.text = parsed ? "a client command (" + describe(*parsed) + ") from the server" : why;
    events.push_back(std::move(e));
    return;
  }
  Message& m = *parsed;
  Event e;
  switch (m.command) {
    case Command::NotifyLineState:
      e.kind = Event::Kind::LineState;
      e.state = m.value[0];
      events.push_back(std::move(e));
      return;
    case Command::NotifyModemState:
      e.kind = Event::Kind::ModemState;
      e.state = m.value[0];
      events.push_back(std::move(e));
      return;
    case Command::FlowControlSuspend:
      e.kind = Event::Kind::Suspend;
      events.push_back(std::move(e));
      return;
    case Command::FlowControlResume:
      e.kind = Event::Kind::Resume;
      events.push_back(std::move(e));
      return;
    case Command::Signature:
      if (m.value.empty()) {  // the server asks for ours (§2)
        appendMessage(wire,
                      Message{Command::Signature, false,
                              std::vector<std::uint8_t>(signature_.begin(), signature_.end())});
        return;
      }
      break;
    default:
      break;
  }
  const auto it = std::find_if(pending_.begin(), pending_.end(),
                               [&](const Pending& p) { return answers(p.request, m); });
  if (it == pending_.end()) {
    ++counters_.unsolicited;
    e.kind = Event::Kind::Unsolicited;
    e.message = std::move(m);
    events.push_back(std::move(e));
    return;
  }
  ++counters_.answers;
  e.kind = Event::Kind::Answer;
  e.id = it->id;
  e.request = std::move(it->request);
  e.accepted = accepts(e.request, m);
  if (!e.accepted) ++counters_.refused;
  e.message = std::move(m);
  pending_.erase(it);
  events.push_back(std::move(e));
}

// --- server ---------------------------------------------------------------

ServerProtocol::ServerProtocol(std::string signature)
    : telnet_(serverPolicy()), signature_(std::move(signature)) {}

void ServerProtocol::open(std::vector<std::uint8_t>& wire) {
  telnet_.request(Side::Local, kBinary, true, wire);
  telnet_.request(Side::Remote, kBinary, true, wire);
  telnet_.request(Side::Local, kSuppressGoAhead, true, wire);
  telnet_.request(Side::Remote, kSuppressGoAhead, true, wire);
  telnet_.request(Side::Remote, kComPortOption, true, wire);
}

void ServerProtocol::receive(std::span<const std::uint8_t> bytes, std::vector<Event>& events,
                             std::vector<std::uint8_t>& wire) {
  scratch_.clear();
  telnet_.receive(bytes, scratch_, wire);
  for (telnet::Event& t : scratch_) {
    switch (t.kind) {
      case telnet::Event::Kind::Data: {
        Event e;
        e.kind = Event::Kind::Data;
        e.bytes = std::move(t.bytes);
        events.push_back(std::move(e));
        break;
      }
      case telnet::Event::Kind::Subnegotiation:
        if (t.option == kComPortOption) onComPortMessage(t.bytes, events, wire);
        break;
      case telnet::Event::Kind::OptionChanged:
        if (t.option == kComPortOption && t.side == Side::Remote) {
          const ComPortState now = t.enabled ? ComPortState::Agreed : ComPortState::Refused;
          if (now != comPort_) {
            const bool ended = comPort_ == ComPortState::Agreed;
            comPort_ = now;
            if (t.enabled || ended) {
              Event e;
              e.kind = t.enabled ? Event::Kind::ComPortAgreed : Event::Kind::ComPortEnded;
              events.push_back(std::move(e));
            }
          }
        }
        break;
      case telnet::Event::Kind::Command:
        break;
    }
  }
}

void ServerProtocol::onComPortMessage(std::span<const std::uint8_t> parameters,
                                      std::vector<Event>& events, std::vector<std::uint8_t>& wire) {
  std::string why;
  auto parsed = parseMessage(parameters, &why);
  if (!parsed || parsed->fromServer) {
    ++malformed_;
    Event e;
    e.kind = Event::Kind::Malformed;
    e.text = parsed ? "a server answer (" + describe(*parsed) + ") from the client" : why;
    events.push_back(std::move(e));
    return;
  }
  Message& m = *parsed;
  switch (m.command) {
    case Command::Signature:
      if (m.value.empty()) {
        reply(Command::Signature, std::vector<std::uint8_t>(signature_.begin(), signature_.end()),
              wire);
      }
      return;  // the client's own signature: nothing to do with it
    case Command::SetLineStateMask:
      lineMask_ = m.value[0];
      reply(m.command, m.value, wire);
      return;
    case Command::SetModemStateMask:
      modemMask_ = m.value[0];
      reply(m.command, m.value, wire);
      return;
    case Command::NotifyModemState:  // a client polling the lines (pySerial's poll_modem)
      reply(Command::NotifyModemState,
            {static_cast<std::uint8_t>(modemStateByte(modem_, modem_) & modemMask_)}, wire);
      return;
    case Command::NotifyLineState:
      reply(Command::NotifyLineState, {0}, wire);
      return;
    case Command::FlowControlSuspend:
    case Command::FlowControlResume: {
      Event e;
      e.kind =
          m.command == Command::FlowControlSuspend ? Event::Kind::Suspend : Event::Kind::Resume;
      events.push_back(std::move(e));
      return;
    }
    default: {
      Event e;
      e.kind = Event::Kind::Request;
      e.message = std::move(m);
      events.push_back(std::move(e));
      return;
    }
  }
}

void ServerProtocol::reply(Command command, std::vector<std::uint8_t> value,
                           std::vector<std::uint8_t>& wire) {
  appendMessage(wire, answer(command, std::move(value)));
}

void ServerProtocol::modemState(const ModemStatus& status, std::vector<std::uint8_t>& wire) {
  using namespace modemstate;
  const std::uint8_t full = modemStateByte(status, modem_);
  // The bits of each line that changed: its state and its delta bit.
  std::uint8_t touched = 0;
  if (status.cts != modem_.cts) touched |= kCts | kDeltaCts;
  if (status.dsr != modem_.dsr) touched |= kDsr | kDeltaDsr;
  if (status.dcd != modem_.dcd) touched |= kCarrierDetect | kDeltaCarrierDetect;
  if (status.ri != modem_.ri) touched |= kRingIndicator | kTrailingEdgeRing;
  modem_ = status;
  if (comPort_ != ComPortState::Agreed || (touched & modemMask_) == 0) return;
  reply(Command::NotifyModemState, {static_cast<std::uint8_t>(full & modemMask_)}, wire);
}

void ServerProtocol::lineState(std::uint8_t bits, std::vector<std::uint8_t>& wire) {
  const std::uint8_t state = static_cast<std::uint8_t>(bits & lineMask_);
  if (comPort_ != ComPortState::Agreed || state == 0) return;
  reply(Command::NotifyLineState, {state}, wire);
}

}  // namespace director::link::rfc2217

// SPDX-License-Identifier: MIT
/// @file
/// @brief The Telnet codec: IAC escaping of data, negotiation by the Q method of RFC 1143,
///        subnegotiations parsed out of the byte stream (telnet.hpp).
#include "core/link/telnet.hpp"

namespace director::link::telnet {
namespace {

constexpr std::uint8_t kCr = 13;
constexpr std::uint8_t kNul = 0;

/// The verb that asks for (yes) or refuses (no) an option on `side`, as we
/// send it: our side is WILL/WONT, the peer's DO/DONT.
std::uint8_t verbFor(Side side, bool yes) {
  if (side == Side::Local) return yes ? kWill : kWont;
  return yes ? kDo : kDont;
}

}  // namespace

void appendData(std::vector<std::uint8_t>& wire, std::span<const std::uint8_t> data, bool binary) {
  wire.reserve(wire.size() + data.size() + data.size() / 16 + 1);
  for (const std::uint8_t b : data) {
    wire.push_back(b);
    if (b == kIac) {
      wire.push_back(kIac);
    } else if (b == kCr && !binary) {
      wire.push_back(kNul);  // RFC 854: a bare CR is CR NUL in the NVT
    }
  }
}

void appendNegotiation(std::vector<std::uint8_t>& wire, std::uint8_t verb, std::uint8_t option) {
  wire.insert(wire.end(), {kIac, verb, option});
}

void appendSubnegotiation(std::vector<std::uint8_t>& wire, std::uint8_t option,
                          std::span<const std::uint8_t> parameters) {
  wire.insert(wire.end(), {kIac, kSb, option});
  for (const std::uint8_t b : parameters) {
    wire.push_back(b);
    if (b == kIac) wire.push_back(kIac);  // RFC 855: IAC inside SB is doubled too
  }
  wire.insert(wire.end(), {kIac, kSe});
}

void appendCommand(std::vector<std::uint8_t>& wire, std::uint8_t command) {
  wire.insert(wire.end(), {kIac, command});
}

std::string verbName(std::uint8_t verb) {
  switch (verb) {
    case kWill:
      return "WILL";
    case kWont:
      return "WONT";
    case kDo:
      return "DO";
    case kDont:
      return "DONT";
    default:
      return "verb " + std::to_string(verb);
  }
}

OptionState Endpoint::state(Side side, std::uint8_t option) const {
  return side == Side::Local ? us_[option].state : him_[option].state;
}

// RFC 1143 §7, "Q Method of Implementing TELNET Option Negotiation": asking
// for an option.
void Endpoint::request(Side side, std::uint8_t option, bool enable,
                       std::vector<std::uint8_t>& wire) {
  Q& o = q(side, option);
  switch (o.state) {
    case OptionState::No:
      if (enable) {
        o.state = OptionState::WantYes;
        appendNegotiation(wire, verbFor(side, true), option);
      }
      return;
    case OptionState::Yes:
      if (!enable) {
        o.state = OptionState::WantNo;
        appendNegotiation(wire, verbFor(side, false), option);
      }
      return;
    case OptionState::WantNo:
      // Enabling while a disable is on its way queues it; disabling again
      // cancels the queued enable.
      o.queuedOpposite = enable;
      return;
    case OptionState::WantYes:
      o.queuedOpposite = !enable;
      return;
  }
}

// RFC 1143 §7: receiving WILL/WONT (the peer's side) or DO/DONT (ours).
void Endpoint::onNegotiation(std::uint8_t verb, std::uint8_t option, std::vector<Event>& events,
                             std::vector<std::uint8_t>& wire) {
  ++counters_.negotiations;
  const Side side = (verb == kWill || verb == kWont) ? Side::Remote : Side::Local;
  const bool yes = verb == kWill || verb == kDo;
  Q& o = q(side, option);
  auto changed = [&](bool enabled) {
    Event e;
    e.kind = Event::Kind::OptionChanged;
    e.option = option;
    e.side = side;
    e.enabled = enabled;
    events.push_back(std::move(e));
  };
  if (yes) {
    switch (o.state) {
      case OptionState::No: {
        const bool agree = side == Side::Local ? policy_.local[option] : policy_.remote[option];
        appendNegotiation(wire, verbFor(side, agree), option);
        if (agree) {
          o.state = OptionState::Yes;
          changed(true);
        }
        return;
      }
      case OptionState::Yes:
        return;  // an acknowledgement of what is so: never answered
      case OptionState::WantNo:
        ++counters_.protocolErrors;  // our disable answered by an enable
        if (o.queuedOpposite) {
          o.state = OptionState::Yes;
          o.queuedOpposite = false;
          changed(true);
        } else {
          o.state = OptionState::No;
        }
        return;
      case OptionState::WantYes:
        if (o.queuedOpposite) {
          o.state = OptionState::WantNo;
          o.queuedOpposite = false;
          appendNegotiation(wire, verbFor(side, false), option);
        } else {
          o.state = OptionState::Yes;
          changed(true);
        }
        return;
    }
    return;
  }
  switch (o.state) {
    case OptionState::No:
      return;
    case OptionState::Yes:
      o.state = OptionState::No;
      appendNegotiation(wire, verbFor(side, false), option);
      changed(false);
      return;
    case OptionState::WantNo:
      if (o.queuedOpposite) {
        o.state = OptionState::WantYes;
        o.queuedOpposite = false;
        appendNegotiation(wire, verbFor(side, true), option);
      } else {
        o.state = OptionState::No;
        changed(false);
      }
      return;
    case OptionState::WantYes:
      o.state = OptionState::No;
      o.queuedOpposite = false;
      changed(false);  // our request was refused
      return;
  }
}

void Endpoint::onCommand(std::uint8_t command, std::vector<Event>& events) {
  ++counters_.commands;
  Event e;
  e.kind = Event::Kind::Command;
  e.command = command;
  events.push_back(std::move(e));
}

void Endpoint::dataByte(std::uint8_t b) {
  data_.push_back(b);
}

void Endpoint::flushData(std::vector<Event>& events) {
  if (data_.empty()) return;
  counters_.dataBytes += data_.size();
  Event e;
  e.kind = Event::Kind::Data;
  e.bytes.swap(data_);
  events.push_back(std::move(e));
  data_.clear();
}

void Endpoint::receive(std::span<const std::uint8_t> bytes, std::vector<Event>& events,
                       std::vector<std::uint8_t>& wire) {
  for (const std::uint8_t b : bytes) {
    switch (parse_) {
      case Parse::Cr:
        parse_ = Parse::Data;
        if (b == kNul) break;  // CR NUL is a bare CR (RFC 854)
        [[fallthrough]];
      case Parse::Data:
        if (b == kIac) {
          parse_ = Parse::Iac;
        } else {
          dataByte(b);
          if (b == kCr && !enabled(Side::Remote, kBinary)) parse_ = Parse::Cr;
        }
        break;
      case Parse::SbIac:
        if (b == kIac) {
          if (sb_.size() < kMaxSubnegotiation)
            sb_.push_back(kIac);
          else
            sbOverflow_ = true;
          parse_ = Parse::SbData;
          break;
        }
        if (b == kSe) {
          flushData(events);
          if (sbOverflow_) {
            ++counters_.subnegotiationsDropped;
          } else {
            ++counters_.subnegotiations;
            Event e;
            e.kind = Event::Kind::Subnegotiation;
            e.option = sbOption_;
            e.bytes = std::move(sb_);
            events.push_back(std::move(e));
          }
          sb_.clear();
          parse_ = Parse::Data;
          break;
        }
        // IAC <command> inside a subnegotiation: the peer never closed it.
        // The parameters are dropped and the command taken as it stands.
        ++counters_.protocolErrors;
        ++counters_.subnegotiationsDropped;
        sb_.clear();
        [[fallthrough]];
      case Parse::Iac:
        parse_ = Parse::Data;
        if (b == kIac) {
          dataByte(kIac);
        } else if (b >= kWill) {
          verb_ = b;
          parse_ = Parse::Verb;
        } else if (b == kSb) {
          parse_ = Parse::SbOption;
        } else if (b == kSe) {
          ++counters_.protocolErrors;  // SE with no SB open
        } else if (b > kSe) {
          flushData(events);
          onCommand(b, events);
        } else {
          // IAC before a byte that is no command: the peer did not double
          // a data 255. Keep the byte as data.
          ++counters_.protocolErrors;
          dataByte(b);
        }
        break;
      case Parse::Verb:
        flushData(events);
        onNegotiation(verb_, b, events, wire);
        parse_ = Parse::Data;
        break;
      case Parse::SbOption:
        sbOption_ = b;
        sb_.clear();
        sbOverflow_ = false;
        parse_ = Parse::SbData;
        break;
      case Parse::SbData:
        if (b == kIac) {
          parse_ = Parse::SbIac;
        } else if (sb_.size() < kMaxSubnegotiation) {
          sb_.push_back(b);
        } else {
          sbOverflow_ = true;
        }
        break;
    }
  }
  flushData(events);
}

}  // namespace director::link::telnet

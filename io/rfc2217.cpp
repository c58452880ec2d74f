// SPDX-License-Identifier: MIT
/// @file
/// @brief RFC 2217 over TCP: the driver's end (connect, the line-settings handshake with its
///        quiet-spell rule, settings and modem lines as link capabilities) and the emulator's
///        served port (rfc2217.hpp).
#include "io/rfc2217.hpp"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <utility>

#include "io/termios.hpp"

namespace director::io {
namespace {

namespace ip = boost::asio::ip;
namespace r = link::rfc2217;
using r::Command;
using r::Message;

constexpr std::size_t kHeldForHostLimit = 64 * 1024;
/// The wait for answers ends this long after the last answer came (or
/// kQuietRoundTrips times the first answer's delay, if longer) when some
/// requests stay unanswered.
constexpr Duration kQuietAfterAnswers = std::chrono::milliseconds(100);
constexpr int kQuietRoundTrips = 8;

bool wouldBlock(const boost::system::error_code& error) {
  return error == boost::asio::error::would_block || error == boost::asio::error::try_again;
}

std::string millis(Duration d) {
  return std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(d).count()) + " ms";
}

/// poll() on one descriptor until `events` or the deadline; the number of
/// ready descriptors (0 on timeout), -1 on an error other than EINTR.
int pollUntil(int fd, short events, Instant deadline, Instant now) {
  const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - now).count();
  pollfd p{fd, events, 0};
  const int n = ::poll(&p, 1, static_cast<int>(std::max<std::int64_t>(left, 0)));
  if (n < 0 && errno == EINTR) return 0;
  return n;
}

}  // namespace

// --- client ---------------------------------------------------------------

Rfc2217HostEnd::Rfc2217HostEnd(RealtimeRunner& runner, std::string name,
                               const link::LineSettings& settings, const HostLinkOptions& options)
    : StreamHostEnd(runner, std::move(name), options),
      settings_(settings),
      replyTimeout_(options.rfc2217ReplyTimeout) {}

std::unique_ptr<Rfc2217HostEnd> Rfc2217HostEnd::connect(RealtimeRunner& runner,
                                                        const std::string& host, std::uint16_t port,
                                                        const link::LineSettings& settings,
                                                        Status& status,
                                                        const HostLinkOptions& options) {
  std::unique_ptr<Rfc2217HostEnd> end(
      new Rfc2217HostEnd(runner, detail::hostPortText(host, port), settings, options));
  status = detail::connectTcp(runner, end->stream_, host, port);
  if (!status) return nullptr;
  boost::system::error_code error;
  end->stream_.non_blocking(true, error);
  if (error) {
    status = {Errc::IoError,
              "cannot make the socket to " + end->name_ + " non-blocking: " + error.message()};
    return nullptr;
  }
  status = end->handshake(settings);
  if (!status) return nullptr;
  end->armRead();
  return end;
}

std::string Rfc2217HostEnd::peerClosedReason(const std::string& error) const {
  return "the RFC 2217 server at " + name_ + " closed the connection (" + error + ")";
}

link::Capabilities Rfc2217HostEnd::capabilities() const {
  return {lineVerdict_.supported, rtsVerdict_.supported && dtrVerdict_.supported, "rfc2217"};
}

Status Rfc2217HostEnd::handshake(const link::LineSettings& settings) {
  using namespace r::control;
  // What the device sent before we came is stale, as a local open's
  // tcflush makes it: data is dropped until the purge below is answered.
  purging_ = true;
  std::vector<std::uint8_t> wire;
  protocol_.open(wire);
  send(wire);
  const Instant latest = runner_.now() + replyTimeout_;
  if (!waitUntil([this] { return protocol_.comPort() != r::ComPortState::Negotiating; },
                 [latest] { return latest; })) {
    return {Errc::IoError, "the server at " + name_ + " closed the connection while negotiating"};
  }
  if (protocol_.comPort() != r::ComPortState::Agreed) {
    const std::string why =
        protocol_.comPort() == r::ComPortState::Refused
            ? "refused COM-PORT-OPTION (RFC 2217)"
            : "did not answer the Telnet negotiation within " + millis(replyTimeout_);
    const Verdict none{false, "the server at " + name_ + " " + why +
                                  ": set the line on the server (or use tcp:HOST:PORT for a raw "
                                  "TCP port)"};
    lineVerdict_ = rtsVerdict_ = dtrVerdict_ = purgeVerdict_ = none;
    purging_ = false;
    warn(none.reason);
    return Status::ok();
  }

  std::vector<Message> requests = r::lineRequests(settings);
  const std::size_t flow = requests.size();
  requests.push_back(r::setControl(kFlowNone));
  const std::size_t dtr = requests.size();
  requests.push_back(r::setControl(kDtrOn));  // a local open raises DTR and RTS
  const std::size_t rts = requests.size();
  requests.push_back(r::setControl(kRtsOn));
  // Not waited for: ser2net meets each mask with a notification, not its
  // answer; the signature is for logs.
  std::vector<std::uint8_t> notices;
  protocol_.sendUnawaited(
      r::setLineStateMask(r::linestate::kBreakDetect | r::linestate::kFramingError |
                          r::linestate::kParityError | r::linestate::kOverrunError),
      notices);
  protocol_.sendUnawaited(r::setModemStateMask(0xFF), notices);
  protocol_.sendUnawaited(Message{Command::Signature, false, {}}, notices);
  send(notices);
  const std::size_t purge = requests.size();
  requests.push_back(r::purgeData(r::purge::kReceiveBuffer));
  std::vector<std::optional<Message>> answers;
  if (!exchange(requests, answers)) {
    return {Errc::IoError, "the server at " + name_ + " closed the connection while negotiating"};
  }

  Status line = Status::ok();
  for (std::size_t i = 0; i < flow && line; ++i) {
    if (!answers[i] || answers[i]->value != requests[i].value)
      line = refusal(requests[i], answers[i]);
  }
  if (!line) {
    return {Errc::Unsupported, line.reason() + " (asked for " + settings.toString() + ")"};
  }
  settings_ = settings;
  lineVerdict_ = {true, {}};
  auto modemVerdict = [&](std::size_t i, bool& state) {
    if (answers[i] && answers[i]->value == requests[i].value) {
      state = true;
      return Verdict{true, {}};
    }
    return Verdict{false, refusal(requests[i], answers[i]).reason()};
  };
  dtrVerdict_ = modemVerdict(dtr, modem_.dtr);
  rtsVerdict_ = modemVerdict(rts, modem_.rts);
  if (!rtsVerdict_.supported || !dtrVerdict_.supported) {
    warn(name() +
         ": no modem lines: " + (rtsVerdict_.supported ? dtrVerdict_.reason : rtsVerdict_.reason));
  }
  if (!answers[flow] || answers[flow]->value != requests[flow].value) {
    warn(name() + ": " + refusal(requests[flow], answers[flow]).reason());
  }
  if (answers[purge]) {
    purgeVerdict_ = {true, {}};
  } else {
    purgeVerdict_ = {false, refusal(requests[purge], answers[purge]).reason()};
  }
  return Status::ok();
}

Status Rfc2217HostEnd::refusal(const Message& asked, const std::optional<Message>& answered) const {
  if (!answered) {
    return {Errc::Unsupported, "the server at " + name_ + " did not answer " + r::describe(asked) +
                                   " (ser2net leaves a value its port cannot take unanswered)"};
  }
  return {Errc::Unsupported, "the server at " + name_ + " answered " + r::describe(*answered) +
                                 " to " + r::describe(asked)};
}

bool Rfc2217HostEnd::exchange(const std::vector<Message>& requests,
                              std::vector<std::optional<Message>>& answers) {
  std::vector<std::uint8_t> wire;
  awaited_.clear();
  answered_.assign(requests.size(), std::nullopt);
  for (const Message& m : requests) {
    const std::uint64_t id = protocol_.send(m, wire);
    awaited_.push_back(id);
    if (m.command == Command::PurgeData) {
      purgeId_ = id;
      purging_ = true;
    }
  }
  send(wire);
  // A server answers the commands it takes in about one round trip, in the
  // order they came; one it will not take it may never answer (ser2net).
  // So once some answers are in, a quiet spell after the last of them,
  // several times the first one's delay, ends the wait early; the reply
  // timeout bounds it in any case.
  const Instant sent = runner_.now();
  const Instant latest = sent + replyTimeout_;
  firstAnswerAt_.reset();
  lastAnswerAt_.reset();
  const auto deadline = [&] {
    if (!firstAnswerAt_) return latest;
    const Duration quiet =
        std::max<Duration>(kQuietAfterAnswers, kQuietRoundTrips * (*firstAnswerAt_ - sent));
    return std::min(latest, *lastAnswerAt_ + quiet);
  };
  waitUntil(
      [this] {
        return std::all_of(answered_.begin(), answered_.end(),
                           [](const auto& a) { return a.has_value(); });
      },
      deadline);
  for (std::size_t i = 0; i < awaited_.size(); ++i) {
    if (answered_[i]) continue;
    protocol_.abandon(awaited_[i]);
    if (awaited_[i] == purgeId_) {
      purgeId_ = 0;
      purging_ = false;
    }
  }
  answers = std::move(answered_);
  answered_.clear();
  awaited_.clear();
  return open_;
}

bool Rfc2217HostEnd::waitUntil(const std::function<bool()>& done,
                               const std::function<Instant()>& deadlineNow) {
  const bool outer = waiting_;
  waiting_ = true;
  while (open_ && !done()) {
    const Instant deadline = deadlineNow();
    if (!flushOutbox(deadline)) break;
    const Instant now = runner_.now();
    if (now >= deadline) break;
    const int ready = pollUntil(stream_.native_handle(), POLLIN, deadline, now);
    if (ready < 0) {
      hangUp("poll on the connection to " + name_ + " failed: " + errnoText(errno));
      break;
    }
    if (ready > 0) readAvailable();
  }
  waiting_ = outer;
  if (!waiting_ && !held_.empty() && !deliveryPosted_) {
    // What arrived while the call waited reaches the handler in a task of
    // its own (never inside the call).
    deliveryPosted_ = true;
    runner_.post([this, alive = std::weak_ptr<int>(alive_)] {
      if (alive.expired()) return;
      deliveryPosted_ = false;
      deliverHeld();
    });
  }
  return open_;
}

void Rfc2217HostEnd::send(const std::vector<std::uint8_t>& wire) {
  if (!open_ || wire.empty()) return;
  outbox_.insert(outbox_.end(), wire.begin(), wire.end());
  tryWrite();
}

void Rfc2217HostEnd::tryWrite() {
  while (open_ && !outbox_.empty()) {
    boost::system::error_code error;
    const std::size_t n = stream_.write_some(boost::asio::buffer(outbox_), error);
    if (wouldBlock(error)) {
      armWrite();
      return;
    }
    if (error) {
      hangUp("write to " + name_ + " failed: " + error.message());
      return;
    }
    outbox_.erase(outbox_.begin(), outbox_.begin() + static_cast<std::ptrdiff_t>(n));
  }
}

void Rfc2217HostEnd::armWrite() {
  if (writeArmed_) return;
  writeArmed_ = true;
  stream_.async_wait(ip::tcp::socket::wait_write, [this, alive = std::weak_ptr<int>(alive_)](
                                                      const boost::system::error_code& e) {
    if (alive.expired()) return;
    writeArmed_ = false;
    if (e == boost::asio::error::operation_aborted || !open_) return;
    tryWrite();
  });
}

bool Rfc2217HostEnd::flushOutbox(Instant deadline) {
  while (open_ && !outbox_.empty()) {
    tryWrite();
    if (outbox_.empty() || !open_) break;
    const Instant now = runner_.now();
    if (now >= deadline) return false;
    if (pollUntil(stream_.native_handle(), POLLOUT, deadline, now) < 0) return false;
  }
  return open_;
}

void Rfc2217HostEnd::armRead() {
  stream_.async_wait(ip::tcp::socket::wait_read, [this, alive = std::weak_ptr<int>(alive_)](
                                                     const boost::system::error_code& e) {
    if (alive.expired() || e == boost::asio::error::operation_aborted || !open_) return;
    if (e) {
      hangUp("waiting on " + name_ + " failed: " + e.message());
      return;
    }
    readAvailable();
    if (open_) armRead();
  });
}

void Rfc2217HostEnd::readAvailable() {
  while (open_) {
    boost::system::error_code error;
    const std::size_t n = stream_.read_some(boost::asio::buffer(readBuffer_), error);
    if (n > 0) ingest(std::span<const std::uint8_t>(readBuffer_.data(), n), runner_.now());
    if (wouldBlock(error)) return;
    if (error == boost::asio::error::eof || error == boost::asio::error::connection_reset) {
      hangUp(peerClosedReason(error.message()));
      return;
    }
    if (error) {
      hangUp("read from " + name_ + " failed: " + error.message());
      return;
    }
  }
}

void Rfc2217HostEnd::ingest(std::span<const std::uint8_t> bytes, Instant at) {
  using Kind = r::ClientProtocol::Event::Kind;
  events_.clear();
  std::vector<std::uint8_t> reply;
  protocol_.receive(bytes, events_, reply);
  send(reply);
  for (auto& e : events_) {
    switch (e.kind) {
      case Kind::Data:
        if (!purging_) held_.push_back(Held{std::move(e.bytes), at});
        break;
      case Kind::Answer:
        if (e.id == purgeId_) {
          purgeId_ = 0;
          purging_ = false;
        }
        for (std::size_t i = 0; i < awaited_.size(); ++i) {
          if (awaited_[i] != e.id) continue;
          answered_[i] = std::move(e.message);
          if (!firstAnswerAt_) firstAnswerAt_ = at;
          lastAnswerAt_ = at;
        }
        break;
      case Kind::Unsolicited: {
        // An answer that came too late, or a change made at the server.
        const Message& m = e.message;
        if (m.command == Command::Signature) {
          signature_.assign(m.value.begin(), m.value.end());
        } else if (r::applyAnswer(m, settings_)) {
          warn(name() + ": the server now uses " + settings_.toString() + " (" + r::describe(m) +
               ")");
        } else if (m.command == Command::SetControl && !m.value.empty()) {
          using namespace r::control;
          if (m.value[0] == kRtsOn || m.value[0] == kRtsOff) modem_.rts = m.value[0] == kRtsOn;
          if (m.value[0] == kDtrOn || m.value[0] == kDtrOff) modem_.dtr = m.value[0] == kDtrOn;
        }
        break;
      }
      case Kind::LineState: {
        using namespace r::linestate;
        if (e.state & kFramingError) ++lineErrors_.framing;
        if (e.state & kParityError) ++lineErrors_.parity;
        if (e.state & kOverrunError) ++lineErrors_.overrun;
        if (e.state & kBreakDetect) ++lineErrors_.breaks;
        // At least one character had a bad stop or parity bit; the server
        // does not say how many.
        if (e.state & (kFramingError | kParityError)) ++counters_.framingErrors;
        if (e.state & kOverrunError) ++counters_.bytesDroppedOverflow;
        break;
      }
      case Kind::ModemState:
        modemStatus_ = r::modemStatusOf(e.state);
        break;
      case Kind::Suspend:
        suspended_ = true;
        break;
      case Kind::Resume:
        suspended_ = false;
        if (!heldData_.empty()) {
          std::vector<std::uint8_t> data;
          data.swap(heldData_);
          transmit(data);
        }
        break;
      case Kind::ComPortAgreed:
        break;
      case Kind::ComPortRefused:
        if (lineVerdict_.supported) {
          lineVerdict_ = rtsVerdict_ = dtrVerdict_ = purgeVerdict_ =
              Verdict{false, "the server at " + name_ + " ended COM-PORT-OPTION"};
          warn(lineVerdict_.reason);
        }
        break;
      case Kind::Malformed:
        if (protocol_.counters().malformed == 1) warn(name() + ": " + e.text);
        break;
    }
  }
  if (!waiting_) deliverHeld();
}

void Rfc2217HostEnd::deliverHeld() {
  while (!held_.empty()) {
    const Held h = std::move(held_.front());
    held_.pop_front();
    gate_.accept(h.bytes, h.at);
  }
}

void Rfc2217HostEnd::transmit(std::span<const std::uint8_t> bytes) {
  if (suspended_) {
    heldData_.insert(heldData_.end(), bytes.begin(), bytes.end());
    return;
  }
  std::vector<std::uint8_t> wire;
  protocol_.encodeData(bytes, wire);
  send(wire);
}

Status Rfc2217HostEnd::setLineSettings(const link::LineSettings& settings) {
  if (!open_) return {Errc::Closed, name() + " is closed"};
  if (settings.baud == 0 || settings.dataBits < 5 || settings.dataBits > 8 ||
      settings.stopBits < 1 || settings.stopBits > 2) {
    return {Errc::InvalidArgument, "bad line settings " + settings.toString()};
  }
  if (!lineVerdict_.supported) {
    return {Errc::Unsupported,
            "line settings " + settings.toString() + " cannot be set: " + lineVerdict_.reason};
  }
  const std::vector<Message> requests = r::lineRequests(settings);
  std::vector<std::optional<Message>> answers;
  if (!exchange(requests, answers)) return {Errc::Closed, name() + " closed"};
  Status first = Status::ok();
  for (std::size_t i = 0; i < requests.size(); ++i) {
    if (answers[i]) r::applyAnswer(*answers[i], settings_);  // the value in use, either way
    if (answers[i] && answers[i]->value == requests[i].value) continue;
    if (first) first = refusal(requests[i], answers[i]);
  }
  if (!first)
    return {first.code(), first.reason() + " (the port is at " + settings_.toString() + ")"};
  return Status::ok();
}

Status Rfc2217HostEnd::setModemLine(bool rts, bool asserted) {
  using namespace r::control;
  const char* line = rts ? "RTS" : "DTR";
  if (!open_) return {Errc::Closed, name() + " is closed"};
  Verdict& verdict = rts ? rtsVerdict_ : dtrVerdict_;
  if (!verdict.supported) {
    return {Errc::Unsupported,
            std::string(line) + " cannot be driven on " + name() + ": " + verdict.reason};
  }
  const Message request =
      r::setControl(rts ? (asserted ? kRtsOn : kRtsOff) : (asserted ? kDtrOn : kDtrOff));
  std::vector<std::optional<Message>> answers;
  if (!exchange({request}, answers)) return {Errc::Closed, name() + " closed"};
  bool& state = rts ? modem_.rts : modem_.dtr;
  if (answers[0] && answers[0]->value == request.value) {
    state = asserted;
    return Status::ok();
  }
  if (answers[0] && !answers[0]->value.empty()) {
    const std::uint8_t v = answers[0]->value[0];
    if (v == (rts ? kRtsOn : kDtrOn)) state = true;
    if (v == (rts ? kRtsOff : kDtrOff)) state = false;
  }
  return refusal(request, answers[0]);
}

Status Rfc2217HostEnd::setRts(bool asserted) {
  return setModemLine(true, asserted);
}
Status Rfc2217HostEnd::setDtr(bool asserted) {
  return setModemLine(false, asserted);
}

Status Rfc2217HostEnd::flushInput() {
  gate_.clear();
  held_.clear();
  if (!open_) return {Errc::Closed, name() + " is closed"};
  if (!purgeVerdict_.supported) {
    // No PURGE-DATA: drop what has reached us; the Telnet stream is still
    // decoded (answers and notifications must not be lost with the data).
    const bool outer = waiting_;
    waiting_ = true;
    purging_ = true;
    readAvailable();
    purging_ = false;
    waiting_ = outer;
    return Status::ok();
  }
  const Message request = r::purgeData(r::purge::kReceiveBuffer);
  std::vector<std::optional<Message>> answers;
  if (!exchange({request}, answers)) return {Errc::Closed, name() + " closed"};
  if (answers[0]) return Status::ok();
  purgeVerdict_ = {false, refusal(request, answers[0]).reason()};
  return {Errc::Unsupported, purgeVerdict_.reason};
}

// --- server ---------------------------------------------------------------

std::unique_ptr<Rfc2217DeviceLink> Rfc2217DeviceLink::listen(
    RealtimeRunner& runner, const std::string& host, std::uint16_t port,
    const link::LineSettings& settings, const DeviceLinkOptions& options, Status& status) {
  auto acceptor = bindAcceptor(runner, host, port, options, status);
  if (!acceptor) return nullptr;
  std::unique_ptr<Rfc2217DeviceLink> link(
      new Rfc2217DeviceLink(runner, settings, options, std::move(*acceptor)));
  link->accept();
  return link;
}

Rfc2217DeviceLink::Rfc2217DeviceLink(RealtimeRunner& runner, const link::LineSettings& settings,
                                     const DeviceLinkOptions& options, ip::tcp::acceptor acceptor)
    : TcpDeviceLink(runner, settings, options, std::move(acceptor)) {}

void Rfc2217DeviceLink::setModem(link::ModemControl modem) {
  if (modem == modem_) return;
  modem_ = modem;
  if (modemHandler_) modemHandler_(modem_, runner().now());
}

void Rfc2217DeviceLink::connectionOpened() {
  protocol_.emplace();
  hostSettings_.reset();
  suspended_ = false;
  heldForHost_.clear();
  wire_.clear();
  protocol_->open(wire_);
  protocol_->modemState(status_, wire_);  // the lines as they are (sent once agreed)
  sendRaw(wire_);
  // A host connecting opens the port: DTR and RTS rise.
  setModem({true, true});
}

void Rfc2217DeviceLink::connectionClosed() {
  protocol_.reset();
  hostSettings_.reset();
  refreshLineModel();
  setModem({false, false});  // closing the port drops them (HUPCL)
}

void Rfc2217DeviceLink::connectionBytes(std::span<const std::uint8_t> bytes) {
  using Kind = r::ServerProtocol::Event::Kind;
  if (!protocol_) return;
  events_.clear();
  wire_.clear();
  protocol_->receive(bytes, events_, wire_);
  for (auto& e : events_) {
    switch (e.kind) {
      case Kind::Data:
        fromHost(e.bytes);
        break;
      case Kind::Request:
        onRequest(e.message, wire_);
        break;
      case Kind::Suspend:
        suspended_ = true;
        break;
      case Kind::Resume:
        suspended_ = false;
        if (!heldForHost_.empty()) protocol_->encodeData(heldForHost_, wire_);
        heldForHost_.clear();
        break;
      case Kind::ComPortAgreed:
        // As ser2net does: the modem lines as they are, at once.
        protocol_->reply(Command::NotifyModemState, {r::modemStateByte(status_, status_)}, wire_);
        break;
      case Kind::ComPortEnded:
      case Kind::Malformed:
        break;
    }
  }
  sendRaw(wire_);
}

void Rfc2217DeviceLink::onRequest(const Message& m, std::vector<std::uint8_t>& wire) {
  using namespace r::control;
  const link::LineSettings current = hostSettings_.value_or(lineSettings());
  link::LineSettings next = current;
  const std::uint8_t v = m.value.empty() ? 0 : m.value[0];
  auto setHost = [&] {
    hostSettings_ = next;
    refreshLineModel();
  };
  switch (m.command) {
    case Command::SetBaudRate: {
      const std::uint32_t baud = r::baudOf(m.value).value_or(0);
      // A baud a UART cannot take (termios has no constant) keeps the one in use.
      if (baud != 0 && link::isStandardBaud(baud)) {
        next.baud = baud;
        setHost();
      }
      protocol_->reply(m.command, r::setBaudRate(hostSettings_.value_or(current).baud).value, wire);
      return;
    }
    case Command::SetDataSize:
      if (v >= 5 && v <= 8) {
        next.dataBits = v;
        setHost();
      }
      protocol_->reply(m.command, {hostSettings_.value_or(current).dataBits}, wire);
      return;
    case Command::SetParity:
      if (const auto p = r::parityOf(v)) {
        next.parity = *p;
        setHost();
      }
      protocol_->reply(m.command, {r::parityValue(hostSettings_.value_or(current).parity)}, wire);
      return;
    case Command::SetStopSize:
      if (const auto s = r::stopBitsOf(v)) {
        next.stopBits = *s;
        setHost();
      }
      protocol_->reply(m.command, {hostSettings_.value_or(current).stopBits}, wire);
      return;
    case Command::SetControl: {
      const auto group = r::controlGroup(v);
      if (!group) return;  // no such setting: nothing to answer with
      switch (*group) {
        case r::ControlGroup::Rts:
          if (v != kRequestRts) setModem({v == kRtsOn, modem_.dtr});
          protocol_->reply(m.command, {modem_.rts ? kRtsOn : kRtsOff}, wire);
          return;
        case r::ControlGroup::Dtr:
          if (v != kRequestDtr) setModem({modem_.rts, v == kDtrOn});
          protocol_->reply(m.command, {modem_.dtr ? kDtrOn : kDtrOff}, wire);
          return;
        // The emulated line has no flow control and sends no BREAK: the
        // answer is the value in use, which refuses anything else.
        case r::ControlGroup::OutboundFlow:
          protocol_->reply(m.command, {kFlowNone}, wire);
          return;
        case r::ControlGroup::InboundFlow:
          protocol_->reply(m.command, {kInboundFlowNone}, wire);
          return;
        case r::ControlGroup::Break:
          protocol_->reply(m.command, {kBreakOff}, wire);
          return;
      }
      return;
    }
    case Command::PurgeData:
      if (v < r::purge::kReceiveBuffer || v > r::purge::kBothBuffers) return;
      if (v & r::purge::kReceiveBuffer) {
        // The server's receive buffer is what the device sent that the
        // host has not been sent (held while it suspended us); what is
        // already in the socket cannot be called back.
        countDiscarded(heldForHost_.size());
        heldForHost_.clear();
      }
      if (v & r::purge::kTransmitBuffer) purgeTowardDevice();
      protocol_->reply(m.command, {v}, wire);
      return;
    default:
      return;
  }
}

void Rfc2217DeviceLink::sendToHost(std::span<const std::uint8_t> bytes) {
  if (!protocol_) return;
  if (suspended_) {
    const std::size_t room = kHeldForHostLimit - std::min(kHeldForHostLimit, heldForHost_.size());
    const std::size_t kept = std::min(room, bytes.size());
    heldForHost_.insert(heldForHost_.end(), bytes.begin(),
                        bytes.begin() + static_cast<std::ptrdiff_t>(kept));
    countDiscarded(bytes.size() - kept);
    return;
  }
  std::vector<std::uint8_t> wire;
  protocol_->encodeData(bytes, wire);
  if (!sendRaw(wire)) countDiscarded(bytes.size());  // a host that does not read
}

void Rfc2217DeviceLink::garbledTowardHost(std::uint64_t) {
  if (!protocol_) return;
  std::vector<std::uint8_t> wire;
  protocol_->lineState(r::linestate::kFramingError, wire);
  sendRaw(wire);
}

void Rfc2217DeviceLink::setModemStatus(const link::ModemStatus& status) {
  status_ = status;
  if (!protocol_) return;
  std::vector<std::uint8_t> wire;
  protocol_->modemState(status, wire);
  sendRaw(wire);
}

}  // namespace director::io

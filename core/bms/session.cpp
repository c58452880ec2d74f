// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements session.hpp: The server side of one BMS connection, without I/O.
#include "core/bms/session.hpp"

#include <algorithm>
#include <limits>

#include "core/bms/values.hpp"

namespace director::bms {

ServerSession::ServerSession(Executor& executor, FrameSource& source, SessionLimits limits,
                             std::uint32_t sessionId, std::function<void()> wake)
    : executor_(executor),
      source_(source),
      limits_(limits),
      id_(sessionId),
      wake_(std::move(wake)),
      helloTimer_(executor) {
  limits_.queueRecords = std::max<std::size_t>(limits_.queueRecords, 1);
  // § 7: a client that never says HELLO must not hold a slot for ever.
  helloTimer_.armAfter(limits_.helloTimeout, [this] {
    close(ErrorCode::HandshakeTimeout,
          "no HELLO within " + formatDuration(limits_.helloTimeout) + " of connecting");
  });
}

void ServerSession::onBytes(bytes::ByteSpan data) {
  feed(data);
  serve(std::numeric_limits<std::size_t>::max());
}

void ServerSession::feed(bytes::ByteSpan data) {
  if (state_ == State::Closing) return;  // § 4.4: after ERROR the server reads nothing more
  decoder_.feed(data);
}

bool ServerSession::serve(std::size_t maxMessages) {
  ClientMessage message;
  for (std::size_t handled = 0; state_ != State::Closing; ++handled) {
    if (handled == maxMessages) return decoder_.buffered() > 0;
    const auto step = decoder_.next(message);
    if (step == ServerSideDecoder::Step::NeedMore) return false;
    if (step == ServerSideDecoder::Step::Error) {
      const DecodeError& e = *decoder_.error();
      close(e.code, e.reason + " (message at byte " + std::to_string(e.offset) + " of the stream)");
      return false;
    }
    ++stats_.messagesIn;
    handle(message);
  }
  return false;
}

void ServerSession::handle(const ClientMessage& message) {
  if (const auto* hello = std::get_if<Hello>(&message)) return onHello(*hello);
  if (state_ != State::Active) {
    close(ErrorCode::Unexpected, std::holds_alternative<Configure>(message)
                                     ? "CONFIGURE before HELLO"
                                     : "POLL before HELLO");
    return;
  }
  if (const auto* configure = std::get_if<Configure>(&message)) return onConfigure(*configure);
  onPoll();
}

bool ServerSession::accept(const SessionConfig& config) {
  const SourceInfo& info = source_.info();
  if (auto e = validateConfig(config, limits_.maxRateMilliHz, info.available)) {
    close(e->code, e->reason);
    return false;
  }
  config_ = config;
  ++configSequence_;
  ++stats_.configurations;
  if (config_.mode == Mode::Stream) pacer_.start(config_.rateMilliHz, info.nominalRateHz);
  return true;
}

void ServerSession::onHello(const Hello& hello) {
  if (state_ != State::AwaitingHello) {
    close(ErrorCode::Unexpected, "a second HELLO; change the configuration with CONFIGURE");
    return;
  }
  if (admission_) {
    if (auto refusal = admission_()) {
      close(ErrorCode::ServerFull, std::move(*refusal));
      return;
    }
  }
  if (!accept(hello.config)) return;
  helloTimer_.cancel();
  version_ = std::min(hello.version, kProtocolVersion);  // § 7 version negotiation
  state_ = State::Active;
  const SourceInfo& info = source_.info();
  Welcome welcome;
  welcome.version = version_;
  welcome.flags = info.replayTimeline ? kWelcomeReplayTimeline : 0;
  welcome.sessionId = id_;
  welcome.maxRateMilliHz = limits_.maxRateMilliHz;
  welcome.modelRateMilliHz = toMilliHz(info.nominalRateHz);
  welcome.available = info.available;
  welcome.midnightAt = info.midnightAt;
  welcome.rig = info.rig;
  welcome.subject = info.subject;
  queueControl(encode(welcome));
  queueCalibration();
  subscription_ = source_.subscribe([this](const body::BodyFrame& frame) { onFrame(frame); });
  wake_();
}

void ServerSession::onConfigure(const Configure& configure) {
  if (!accept(configure.config)) return;
  queueCalibration();
  wake_();
}

void ServerSession::onPoll() {
  if (const body::BodyFrame* frame = source_.latest()) {
    queueRecord(*frame, Cause::Poll);
    wake_();
  } else if (pendingPolls_ < limits_.queueRecords) {
    ++pendingPolls_;  // § 7: answered when the first update arrives
  } else {
    ++stats_.pollsDropped;
  }
}

void ServerSession::onFrame(const body::BodyFrame& frame) {
  if (state_ != State::Active) return;
  bool queued = false;
  for (; pendingPolls_ > 0; --pendingPolls_) {
    queueRecord(frame, Cause::Poll);
    queued = true;
  }
  if (config_.mode == Mode::Stream && pacer_.admit(frame.updatedAt)) {
    queueRecord(frame, Cause::Stream);
    queued = true;
  }
  if (queued) wake_();
}

void ServerSession::queueCalibration() {
  Calibration calibration;
  calibration.configSequence = configSequence_;
  calibration.config = config_;
  calibration.limits = calibrationLimits(source_.info().ranges, config_.mask);
  queueControl(encode(calibration));
}

void ServerSession::queueControl(bytes::Bytes message) {
  // § 8: control messages are never dropped, so their number is bounded
  // by closing a client that makes them faster than it reads them.
  if (queuedControl_ >= limits_.queueRecords + 2) {
    close(ErrorCode::TooManyRequests,
          "more than " + std::to_string(limits_.queueRecords) +
              " CALIBRATIONs waiting: the client sends CONFIGUREs without reading");
    return;
  }
  queuedBytes_ += message.size();
  queue_.push_back({std::move(message), false});
  ++queuedControl_;
}

void ServerSession::queueRecord(const body::BodyFrame& frame, Cause cause) {
  DataRecord record;
  record.timestamp = timestampOf(frame.updatedAt, source_.info().midnightAt);
  record.frameSequence = static_cast<std::uint32_t>(frame.sequence);
  record.recordSequence = ++recordSequence_;
  record.mask = config_.mask;
  record.stale = frame.stale & config_.mask;
  record.cause = cause;
  record.modelUpdatedAt = frame.updatedAt;
  record.sentAt = executor_.now();  // restamped by takeOutput()
  quantizeFrame(frame, config_.mask, scratch_);
  record.values.swap(scratch_);
  ++stats_.recordsMade;
  if (queuedData_ >= limits_.queueRecords) {
    // § 8: drop the oldest DATA record; the newest state matters most.
    const auto oldest =
        std::find_if(queue_.begin(), queue_.end(), [](const Queued& q) { return q.data; });
    queuedBytes_ -= oldest->bytes.size();
    queue_.erase(oldest);
    --queuedData_;
    ++stats_.recordsDropped;
  }
  queue_.push_back({encode(record), true});
  queuedBytes_ += queue_.back().bytes.size();
  ++queuedData_;
  scratch_.swap(record.values);
}

void ServerSession::close(ErrorCode code, std::string reason) {
  if (state_ == State::Closing) return;
  state_ = State::Closing;
  helloTimer_.cancel();
  subscription_.reset();
  pendingPolls_ = 0;
  ErrorMessage error{code, std::move(reason)};
  queue_.push_back({encode(error), false});
  queuedBytes_ += queue_.back().bytes.size();
  ++queuedControl_;
  closeReason_ = std::move(error);
  wake_();
}

std::vector<bytes::Bytes> ServerSession::takeOutput(Instant sentAt, std::size_t maxMessages) {
  std::vector<bytes::Bytes> out;
  while (!queue_.empty() && out.size() < maxMessages) {
    Queued& q = queue_.front();
    if (q.data) {
      stampSent(q.bytes, sentAt);
      --queuedData_;
    } else {
      --queuedControl_;
    }
    queuedBytes_ -= q.bytes.size();
    out.push_back(std::move(q.bytes));
    queue_.pop_front();
  }
  stats_.messagesOut += out.size();
  return out;
}

}  // namespace director::bms

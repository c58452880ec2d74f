// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements paced_channel.hpp: One direction of an OS link as the device end sees it.
#include "io/paced_channel.hpp"

#include <utility>

namespace director::io::detail {

PacedChannel::PacedChannel(Executor& executor, link::Direction direction, Deliver deliver,
                           HangupFault hangup)
    : executor_(executor),
      faults_(direction),
      deliver_(std::move(deliver)),
      hangup_(std::move(hangup)),
      timer_(executor),
      hangupTimer_(executor) {}

void PacedChannel::setSettings(const link::LineSettings& transmitter,
                               const link::LineSettings& receiver) {
  if (transmitter == tx_ && receiver == rx_ && (garbler_.has_value() == (tx_ != rx_))) return;
  tx_ = transmitter;
  rx_ = receiver;
  if (tx_ == rx_) {
    garbler_.reset();
  } else {
    garbler_.emplace(tx_, rx_);
  }
}

void PacedChannel::occupy(Instant start) {
  if (start != txFreeAt_) {  // the line was idle, or a stall broke the burst
    burstStart_ = start;
    burstCount_ = 0;
  }
  ++burstCount_;
  txFreeAt_ = tx_.charactersEnd(burstStart_, burstCount_);
}

void PacedChannel::transmit(std::uint8_t value, Instant start) {
  occupy(start);
  ++stats_.bytesOnLine;
  if (garbler_) {
    garbler_->transmit(value, start);
  } else {
    inFlight_.push_back(Arrival{txFreeAt_, value, false});
  }
}

std::size_t PacedChannel::send(std::span<const std::uint8_t> bytes) {
  const std::uint64_t writeId = nextWriteId_++;
  std::size_t lost = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const Instant now = executor_.now();
    Instant start = txFreeAt_ > now ? txFreeAt_ : now;
    link::ByteVerdict verdict = faults_.next(bytes[i], writeId, start);
    if (verdict.stallBefore > Duration::zero()) {
      ++stats_.faultStalls;
      start += verdict.stallBefore;
      txFreeAt_ = start;
      burstStart_ = start;
      burstCount_ = 0;
    }
    for (std::uint8_t garbage : verdict.insertBefore) {
      ++stats_.faultInserted;
      transmit(garbage, start);
      start = txFreeAt_;
    }
    if (verdict.hangUp) {
      // The cable comes out as this byte would start; nothing after it arrives.
      lost = bytes.size() - i;
      hangupTimer_.armAt(start, [this] { hangup_("cable pulled by a hang-up fault"); });
      break;
    }
    if (verdict.drop) {
      // The character still occupies the line; the receiver loses it.
      ++stats_.faultDropped;
      occupy(start);
      continue;
    }
    if (verdict.value != bytes[i]) ++stats_.faultFlipped;
    transmit(verdict.value, start);
  }
  pump();
  return lost;
}

void PacedChannel::whenBacklogAtMost(std::size_t lowWater, std::function<void()> handler) {
  if (inFlight_.size() <= lowWater) {
    if (handler) handler();
    return;
  }
  lowWater_ = lowWater;
  drained_ = std::move(handler);
}

std::size_t PacedChannel::reset() {
  const std::size_t lost = inFlight_.size();
  inFlight_.clear();
  if (drained_) std::exchange(drained_, {})();  // nothing waits any more
  if (garbler_) garbler_.emplace(tx_, rx_);
  timer_.cancel();
  hangupTimer_.cancel();
  txFreeAt_ = Instant::min();
  burstCount_ = 0;
  return lost;
}

void PacedChannel::pump() {
  const Instant now = executor_.now();
  if (garbler_) {
    // The line is known up to where the next byte could start: later sends
    // start no earlier than max(now, txFreeAt).
    const Instant horizon = txFreeAt_ > now ? txFreeAt_ : now;
    for (const link::ReceivedCharacter& c : garbler_->receiveUntil(horizon)) {
      inFlight_.push_back(Arrival{c.at, c.value, c.framingError || c.parityError});
    }
  }
  batch_.clear();
  Instant lastAt{};
  std::uint64_t framingErrors = 0;
  while (!inFlight_.empty() && inFlight_.front().at <= now) {
    const Arrival& a = inFlight_.front();
    batch_.push_back(a.value);
    lastAt = a.at;
    if (a.framingError) ++framingErrors;
    inFlight_.pop_front();
  }
  stats_.bytesDelivered += batch_.size();
  stats_.framingErrors += framingErrors;
  std::optional<Instant> next;
  if (!inFlight_.empty()) next = inFlight_.front().at;
  if (garbler_) {
    if (const auto decision = garbler_->nextDecision(); decision && (!next || *decision < *next)) {
      next = decision;
    }
  }
  if (next) {
    timer_.armAt(*next, [this] { pump(); });
  } else {
    timer_.cancel();
  }
  // Last: the handlers may call back into the owner (and send more).
  if (!batch_.empty()) {
    const std::vector<std::uint8_t> due = std::move(batch_);
    batch_ = {};
    deliver_(due, lastAt, framingErrors);
  }
  if (drained_ && inFlight_.size() <= lowWater_) std::exchange(drained_, {})();
}

}  // namespace director::io::detail

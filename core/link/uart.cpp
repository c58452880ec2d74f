// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements uart.hpp: A bit-level model of one UART line.
#include "core/link/uart.hpp"

#include <utility>

namespace director::link {
namespace {

/// The level of bit cell `bit` of a character (0 = start bit).
bool cellLevel(const LineSettings& s, std::uint8_t value, int bit) {
  if (bit == 0) return false;  // start bit: space
  if (bit <= s.dataBits) return ((value >> (bit - 1)) & 1U) != 0;
  int next = s.dataBits + 1;
  if (s.parity != Parity::None) {
    if (bit == next) {
      int ones = 0;
      for (int i = 0; i < s.dataBits; ++i) ones += (value >> i) & 1;
      const bool odd = (ones & 1) != 0;
      return s.parity == Parity::Even ? odd : !odd;
    }
    ++next;
  }
  return true;  // stop bits: mark
}

}  // namespace

UartLineModel::UartLineModel(LineSettings transmitter, LineSettings receiver)
    : tx_(std::move(transmitter)), rx_(std::move(receiver)) {}

void UartLineModel::transmit(std::uint8_t value, Instant start) {
  sent_.push_back(Sent{value, start});
}

bool UartLineModel::level(Instant t) const {
  for (const Sent& s : sent_) {
    if (t < s.start) break;
    const Instant end = tx_.charactersEnd(s.start, 1);
    if (t >= end) continue;
    // Bit cell index: floor((t - start) * baud / 1e9).
    const Int128 elapsed = (t - s.start).count();
    const int bit = static_cast<int>(elapsed * tx_.baud / kNsPerSecond);
    return cellLevel(tx_, s.value, bit);
  }
  return true;
}

std::optional<Instant> UartLineModel::nextFallingEdge(Instant from) const {
  for (const Sent& s : sent_) {
    const int bits = tx_.bitsPerCharacter();
    if (tx_.charactersEnd(s.start, 1) <= from) continue;
    bool previous = true;  // before a start bit the line is always mark
    for (int bit = 0; bit < bits; ++bit) {
      const bool current = cellLevel(tx_, s.value, bit);
      const Instant boundary = nthTick(s.start, bit, kNsPerSecond, tx_.baud);
      if (previous && !current && boundary >= from) return boundary;
      previous = current;
    }
  }
  return std::nullopt;
}

Instant UartLineModel::sampleInstant(Instant edge, int bit) const {
  // Middle of receiver cell `bit`: edge + (2 * bit + 1) / (2 * baud) s.
  return nthTick(edge, 2 * bit + 1, kNsPerSecond, 2 * static_cast<std::int64_t>(rx_.baud));
}

void UartLineModel::prune(Instant before) {
  while (!sent_.empty() && tx_.charactersEnd(sent_.front().start, 1) <= before) sent_.pop_front();
}

std::optional<Instant> UartLineModel::nextDecision() const {
  const auto edge = nextFallingEdge(huntFrom_);
  if (!edge) return std::nullopt;
  return sampleInstant(*edge, rx_.bitsPerCharacter() - 1);
}

std::vector<ReceivedCharacter> UartLineModel::receiveUntil(Instant horizon) {
  std::vector<ReceivedCharacter> out;
  for (;;) {
    const auto edge = nextFallingEdge(huntFrom_);
    if (!edge) break;
    const int bits = rx_.bitsPerCharacter();
    const Instant last = sampleInstant(*edge, bits - 1);
    if (last > horizon) break;  // the line is not known that far yet
    if (level(sampleInstant(*edge, 0))) {
      // The start bit was a glitch shorter than half a receiver cell: a real
      // UART returns to hunting.
      huntFrom_ = *edge + Duration{1};
      continue;
    }
    ReceivedCharacter c;
    int ones = 0;
    for (int i = 0; i < rx_.dataBits; ++i) {
      if (level(sampleInstant(*edge, 1 + i))) {
        c.value = static_cast<std::uint8_t>(c.value | (1U << i));
        ++ones;
      }
    }
    int next = 1 + rx_.dataBits;
    if (rx_.parity != Parity::None) {
      const bool parityBit = level(sampleInstant(*edge, next));
      const bool expected = rx_.parity == Parity::Even ? (ones & 1) != 0 : (ones & 1) == 0;
      c.parityError = parityBit != expected;
      ++next;
    }
    for (int i = 0; i < rx_.stopBits; ++i) {
      if (!level(sampleInstant(*edge, next + i))) c.framingError = true;
    }
    c.at = last;
    out.push_back(c);
    // Hunting for the next start bit begins at the stop-bit sample.
    huntFrom_ = last;
    prune(huntFrom_);
  }
  return out;
}

std::vector<ReceivedCharacter> receiveBackToBack(const LineSettings& tx, const LineSettings& rx,
                                                 const std::vector<std::uint8_t>& bytes,
                                                 Instant start) {
  UartLineModel model(tx, rx);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    model.transmit(bytes[i], tx.charactersEnd(start, static_cast<std::int64_t>(i)));
  }
  // Far enough past the end that every pending character resolves.
  const Instant horizon =
      tx.charactersEnd(start, static_cast<std::int64_t>(bytes.size()) + 2) + 10 * rx.characterTime();
  return model.receiveUntil(horizon);
}

}  // namespace director::link

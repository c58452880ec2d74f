// SPDX-License-Identifier: MIT
/// @file
/// @brief What both eye-tracker decoders share: the few bytes a
///        resynchronising decoder holds (with their arrival instants), the
///        lock state, and the counters that account for every byte.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/bytes.hpp"
#include "core/time.hpp"

namespace director::eye {

/// What a decoder has seen. Every byte fed is in a record, discarded, or
/// still pending: bytesFed == records * recordLength + bytesDiscarded +
/// pending().
struct DecoderCounters {
  std::uint64_t bytesFed = 0;
  std::uint64_t records = 0;
  std::uint64_t bytesDiscarded = 0;
  /// Times the decoder lost lock and went back to hunting.
  std::uint64_t resyncs = 0;
  /// Times it acquired lock (the first lock included).
  std::uint64_t locks = 0;
  /// Candidate records rejected while hunting.
  std::uint64_t candidatesRejected = 0;
};

namespace detail {

/// A fixed-capacity FIFO of bytes and their arrival instants. Capacity is
/// one record plus the bytes that confirm the next header, so it is small
/// and shifting it is cheap. `offset()` is the stream position of [0].
template <std::size_t Capacity>
class ByteWindow {
 public:
  void push(std::uint8_t value, Instant at) {
    bytes_[size_] = value;
    at_[size_] = at;
    ++size_;
  }
  void dropFront(std::size_t n) {
    size_ -= n;
    offset_ += n;
    std::memmove(bytes_.data(), bytes_.data() + n, size_);
    std::copy(at_.begin() + static_cast<std::ptrdiff_t>(n),
              at_.begin() + static_cast<std::ptrdiff_t>(n + size_), at_.begin());
  }

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::uint8_t operator[](std::size_t i) const { return bytes_[i]; }
  [[nodiscard]] Instant at(std::size_t i) const { return at_[i]; }
  [[nodiscard]] bytes::ByteSpan span(std::size_t n) const { return {bytes_.data(), n}; }
  [[nodiscard]] std::uint64_t offset() const { return offset_; }

 private:
  std::array<std::uint8_t, Capacity> bytes_{};
  std::array<Instant, Capacity> at_{};
  std::size_t size_ = 0;
  std::uint64_t offset_ = 0;
};

/// The bookkeeping of a resynchronising decoder. `Derived` supplies
/// `void process(std::vector<Frame>& out, std::size_t& appended)`, run
/// after each byte, and `void onReset()`.
template <class Derived, class Frame, std::size_t Capacity>
class ResyncDecoder {
 public:
  /// Decodes `bytes`, all of which arrived at `at`, appending each complete
  /// record to `out`. Returns the number appended.
  std::size_t feed(bytes::ByteSpan bytes, Instant at, std::vector<Frame>& out) {
    std::size_t appended = 0;
    counters_.bytesFed += bytes.size();
    for (std::uint8_t b : bytes) {
      window_.push(b, at);
      static_cast<Derived*>(this)->process(out, appended);
    }
    return appended;
  }
  std::size_t feed(bytes::ByteSpan bytes, std::vector<Frame>& out) {
    return feed(bytes, kTimeZero, out);
  }

  /// Forgets pending bytes (counted as discarded) and the lock.
  void reset() {
    discardFront(window_.size());
    dropLock();
    static_cast<Derived*>(this)->onReset();
  }

  [[nodiscard]] bool locked() const { return locked_; }
  [[nodiscard]] std::size_t pending() const { return window_.size(); }
  [[nodiscard]] const DecoderCounters& counters() const { return counters_; }

 protected:
  void discardFront(std::size_t n) {
    counters_.bytesDiscarded += n;
    window_.dropFront(n);
  }
  /// A locked stream's framing failed: hunt again.
  void dropLock() {
    if (locked_) {
      locked_ = false;
      ++counters_.resyncs;
    }
  }
  /// A candidate failed: a lost lock if locked, else a rejected candidate.
  void loseLockOrReject() {
    if (locked_) {
      dropLock();
    } else {
      ++counters_.candidatesRejected;
    }
  }
  /// Returns true if this newly acquired the lock.
  bool acquireLock() {
    if (locked_) return false;
    locked_ = true;
    ++counters_.locks;
    return true;
  }
  /// The front `length` bytes were delivered as a record.
  void consumeRecord(std::size_t length) {
    ++counters_.records;
    window_.dropFront(length);
  }

  ByteWindow<Capacity> window_;
  bool locked_ = false;
  DecoderCounters counters_;
};

}  // namespace detail
}  // namespace director::eye

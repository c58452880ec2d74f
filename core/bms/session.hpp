// SPDX-License-Identifier: MIT
/// @file
/// @brief The server side of one BMS connection, without I/O: bytes from
///        the client and frames from the source in, messages to write out.
///
/// Everything the protocol asks of a server for one client lives here
/// (docs/bms-protocol.md § 7–9): the handshake and its timeout, version
/// negotiation, validation with an ERROR that names the field, the
/// calibration block, CONFIGURE mid-session, POLL, the stream scheduling
/// rule, stale masks and sequence numbers, and the bounded queue that
/// drops the oldest records of a client that stops reading. The TCP server
/// (server/) only moves bytes, so all of this runs in virtual time too.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/bms/frame_source.hpp"
#include "core/bms/pacer.hpp"
#include "core/bms/wire.hpp"
#include "core/executor.hpp"

namespace director::bms {

struct SessionLimits {
  std::uint32_t maxRateMilliHz = 1'000'000;  ///< 1000 Hz (§ 9)
  std::size_t queueRecords = 32;             ///< DATA records waiting for the socket (§ 8)
  Duration helloTimeout = std::chrono::seconds(5);
};

struct SessionStats {
  std::uint64_t messagesIn = 0;
  std::uint64_t recordsMade = 0;     ///< DATA records generated (record sequence)
  std::uint64_t recordsDropped = 0;  ///< oldest records dropped from a full queue
  std::uint64_t pollsDropped = 0;    ///< POLLs before the first frame beyond the queue
  std::uint64_t messagesOut = 0;     ///< messages handed to the transport
  std::uint64_t configurations = 0;  ///< HELLO + CONFIGUREs accepted
};

class ServerSession {
 public:
  enum class State { AwaitingHello, Active, Closing };

  /// `wake` is called whenever output is queued or the session starts
  /// closing; the transport then calls takeOutput(). It is called from
  /// inside onBytes(), close() and frame publication, never re-entrantly.
  ServerSession(Executor& executor, FrameSource& source, SessionLimits limits,
                std::uint32_t sessionId, std::function<void()> wake);
  ServerSession(const ServerSession&) = delete;
  ServerSession& operator=(const ServerSession&) = delete;

  /// Bytes the client sent (any fragment): feed() then serve() them all.
  void onBytes(bytes::ByteSpan data);
  /// Bytes the client sent, kept until serve() handles them.
  void feed(bytes::ByteSpan data);
  /// Handles at most `maxMessages` of the messages fed so far (a server's
  /// work budget per connection and turn, so one client cannot keep the
  /// others and the devices waiting). True if it stopped at the budget with
  /// more fed bytes left; false once it needs more bytes or is closing.
  bool serve(std::size_t maxMessages);
  /// Asked at HELLO, before anything is sent: a reason to refuse the client
  /// with server-full (the server has its most clients), or nullopt.
  void setAdmission(std::function<std::optional<std::string>()> admission) {
    admission_ = std::move(admission);
  }
  /// Ends the session: queues ERROR(code, reason) unless one is queued
  /// already, stops reading and streaming. For server-full, shutting-down.
  void close(ErrorCode code, std::string reason);

  [[nodiscard]] bool hasOutput() const { return !queue_.empty(); }
  /// Up to `maxMessages` queued messages in order; DATA messages are
  /// stamped with `sentAt` (the instant they go to the socket).
  [[nodiscard]] std::vector<bytes::Bytes> takeOutput(Instant sentAt, std::size_t maxMessages);

  [[nodiscard]] State state() const { return state_; }
  /// True once the session is over: flush the queued output, then close.
  [[nodiscard]] bool closing() const { return state_ == State::Closing; }
  /// The ERROR this session ended with (set once closing).
  [[nodiscard]] const std::optional<ErrorMessage>& closeReason() const { return closeReason_; }
  [[nodiscard]] const SessionConfig& config() const { return config_; }
  [[nodiscard]] std::uint32_t id() const { return id_; }
  [[nodiscard]] std::uint8_t version() const { return version_; }
  [[nodiscard]] const SessionStats& stats() const { return stats_; }
  [[nodiscard]] std::size_t queuedRecords() const { return queuedData_; }
  /// Bytes of the queued messages (DATA and control).
  [[nodiscard]] std::size_t queuedBytes() const { return queuedBytes_; }
  /// The DATA queue is at its limit: the next record drops the oldest.
  [[nodiscard]] bool queueFull() const { return queuedData_ >= limits_.queueRecords; }

 private:
  struct Queued {
    bytes::Bytes bytes;
    bool data = false;
  };

  void handle(const ClientMessage& message);
  void onHello(const Hello& hello);
  void onConfigure(const Configure& configure);
  void onPoll();
  void onFrame(const body::BodyFrame& frame);
  bool accept(const SessionConfig& config);
  void queueControl(bytes::Bytes message);
  void queueRecord(const body::BodyFrame& frame, Cause cause);
  void queueCalibration();

  Executor& executor_;
  FrameSource& source_;
  SessionLimits limits_;
  std::uint32_t id_;
  std::function<void()> wake_;
  std::function<std::optional<std::string>()> admission_;

  State state_ = State::AwaitingHello;
  ServerSideDecoder decoder_;
  Timer helloTimer_;
  Subscription subscription_;
  StreamPacer pacer_;
  SessionConfig config_;
  std::uint8_t version_ = 0;
  std::uint32_t configSequence_ = 0;
  std::uint32_t recordSequence_ = 0;
  std::size_t pendingPolls_ = 0;  ///< POLLs waiting for the first frame
  std::deque<Queued> queue_;
  std::size_t queuedData_ = 0;
  std::size_t queuedControl_ = 0;
  std::size_t queuedBytes_ = 0;
  std::optional<ErrorMessage> closeReason_;
  SessionStats stats_;
  std::vector<std::int16_t> scratch_;
};

}  // namespace director::bms

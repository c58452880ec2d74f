// SPDX-License-Identifier: MIT
/// @file
/// @brief The bee in another process: the master controller's BeeLink over
///        TCP to `director bee --listen HOST:PORT` (docs/bee-protocol.md),
///        and a feed of that bee's animation frames for the viewer.
///
/// TcpBeeLink::send() is synchronous, as BeeLink is (the controller records
/// each reply in its decision): it writes the line and waits for the line's
/// reply, at most `replyTimeout`, on a private io_context, so it blocks the
/// caller's thread for one round trip (about 0.1 ms on loopback; a "fly
/// like this" sends about 50 data lines first). Lines that get no reply by
/// the protocol (blank, `#` comments) are not sent; `frames` is refused
/// (frames come on a connection of their own: BeeFrameFeed). A timeout, a
/// refused connection or a closed one is an error with the reason, never a
/// hang; the next send() connects again (after `quit`, or a restarted bee).
///
/// BeeFrameFeed runs on the real-time runner: it says `frames on` and keeps
/// the newest frame line (docs/director.md § Frames); older ones are
/// dropped, so a slow consumer costs no memory.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/director/controller.hpp"
#include "io/runner.hpp"

namespace director::beeserver {

struct TcpBeeLinkOptions {
  Duration connectTimeout = std::chrono::seconds(2);
  Duration replyTimeout = std::chrono::seconds(2);
};

class TcpBeeLink final : public control::BeeLink {
 public:
  /// Connects to `director bee --listen host:port`. nullptr with the reason
  /// when nothing answers there.
  static std::unique_ptr<TcpBeeLink> connect(const std::string& host, std::uint16_t port,
                                             Status& status, TcpBeeLinkOptions options = {});
  ~TcpBeeLink() override;
  TcpBeeLink(const TcpBeeLink&) = delete;
  TcpBeeLink& operator=(const TcpBeeLink&) = delete;

  /// One command line (no newline) → "ok" as Status::ok(), "error REASON"
  /// as InvalidArgument with the bee's reason; Timeout, Closed or IoError
  /// when the bee did not answer.
  Status send(std::string_view line) override;

  [[nodiscard]] std::string address() const;  ///< "127.0.0.1:4100"
  [[nodiscard]] bool connected() const;
  [[nodiscard]] std::uint64_t linesSent() const { return sent_; }
  [[nodiscard]] std::uint64_t reconnects() const { return reconnects_; }
  /// The last command's round trip (write to reply), for benchmarks.
  [[nodiscard]] Duration lastRoundTrip() const { return lastRoundTrip_; }

  struct Impl;

 private:
  explicit TcpBeeLink(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  std::uint64_t sent_ = 0;
  std::uint64_t reconnects_ = 0;
  Duration lastRoundTrip_{};
};

/// The animation frames of a bee in another process, on the runner.
class BeeFrameFeed {
 public:
  BeeFrameFeed(io::RealtimeRunner& runner, std::string host, std::uint16_t port);
  ~BeeFrameFeed();
  BeeFrameFeed(const BeeFrameFeed&) = delete;
  BeeFrameFeed& operator=(const BeeFrameFeed&) = delete;

  /// Connects and asks for frames; `onFrame` (optional) sees each line.
  /// Errors (refused, closed) come to `onError` with the reason.
  void start(std::function<void(const std::string& json)> onFrame = {},
             std::function<void(const Status&)> onError = {});
  void stop();

  /// The newest frame line (empty before the first).
  [[nodiscard]] const std::string& latest() const;
  [[nodiscard]] std::uint64_t frames() const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace director::beeserver

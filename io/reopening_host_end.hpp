// SPDX-License-Identifier: MIT
/// @file
/// @brief A host end that outlives its port: when a USB-serial adapter is
///        unplugged (or an emulator's pty goes away) it reports the hang-up
///        as any end does, waits for the port to come back, and opens it
///        again under the same name.
///
/// The driver session holds this end for the life of the rig and never
/// sees the port objects come and go. While the port is there every call
/// goes to it. When it hangs up, the session's hang-up handler runs with
/// the port's reason (the session reports it and keeps its state, as
/// after any hang-up); meanwhile writes are discarded and counted, calls
/// that need the port return Closed, and the end watches the directories
/// it was given (the adapter's /dev/serial/by-id directory, /dev) with
/// inotify (io/dir_watch.hpp), trying again whenever they change and every
/// `retry` as well (a missed event, a node whose permissions udev sets
/// later). Once the port opens again, at the line settings last set,
/// `onReopen` runs in a task of its own: the caller starts the session
/// again, which is its ordinary initialisation (rig/live/live_rig.hpp).
/// counters() add up every port the end has had.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/link/link.hpp"
#include "io/dir_watch.hpp"
#include "io/runner.hpp"

namespace director::io {

class ReopeningHostEnd final : public link::HostEnd {
 public:
  /// Opens the port at `line`: nullptr with the reason in `status`.
  using Opener =
      std::function<std::unique_ptr<link::HostEnd>(const link::LineSettings& line, Status& status)>;
  struct Options {
    /// Directories whose changes may mean the port is back.
    std::vector<std::filesystem::path> watch;
    /// Also tries this often while the port is away.
    Duration retry = std::chrono::seconds(1);
    /// Quiet time after a change before trying (udev sets the node's group
    /// and makes its links just after the kernel makes it).
    Duration settle = std::chrono::milliseconds(50);
  };

  /// Opens the port (the first time must succeed: a wrong path in a rig
  /// file is an error, not a wait). nullptr with the reason on failure.
  static std::unique_ptr<ReopeningHostEnd> open(RealtimeRunner& runner, std::string name,
                                                Opener opener, const link::LineSettings& line,
                                                Options options, Status& status);
  ~ReopeningHostEnd() override;

  /// Runs (in a task of its own) each time the port has been opened again.
  void onReopen(std::function<void(Instant)> handler) { reopenHandler_ = std::move(handler); }
  /// Whether the port is there now.
  [[nodiscard]] bool present() const { return port_ != nullptr; }
  /// Times the port was opened again after going away.
  [[nodiscard]] std::uint64_t reopens() const { return reopens_; }
  /// Why the last attempt to open it again failed ("" if none failed).
  [[nodiscard]] const std::string& lastAttempt() const { return lastAttempt_; }

  // link::ByteEnd
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] link::Capabilities capabilities() const override;
  void write(std::span<const std::uint8_t> bytes) override;
  [[nodiscard]] Instant transmitIdleAt() const override;
  void onReceive(link::ReceiveHandler handler) override;
  void onHangup(link::HangupHandler handler) override { hangupHandler_ = std::move(handler); }
  void setReceiving(bool receiving) override;
  void close() override;
  [[nodiscard]] bool isOpen() const override { return port_ && port_->isOpen(); }
  [[nodiscard]] link::EndCounters counters() const override;

  // link::HostEnd
  Status setLineSettings(const link::LineSettings& settings) override;
  [[nodiscard]] link::LineSettings lineSettings() const override { return line_; }
  Status setRts(bool asserted) override;
  Status setDtr(bool asserted) override;
  [[nodiscard]] link::ModemControl modemControl() const override;
  [[nodiscard]] std::optional<link::ModemStatus> modemStatus() const override;
  Status flushInput() override;

 private:
  ReopeningHostEnd(RealtimeRunner& runner, std::string name, Opener opener,
                   const link::LineSettings& line, Options options);
  void adopt(std::unique_ptr<link::HostEnd> port);
  void portHungUp(const link::Hangup& hangup);
  void waitForPort();
  void tryReopen();
  [[nodiscard]] Status away() const;

  RealtimeRunner& runner_;
  std::string name_;
  Opener opener_;
  link::LineSettings line_;
  Options options_;
  std::unique_ptr<link::HostEnd> port_;
  std::unique_ptr<link::HostEnd> gone_;  ///< the port that hung up, until its handler returned
  link::Capabilities capabilities_{};
  link::ModemControl modem_{};
  link::EndCounters earlier_;  ///< the ports before this one, and what was written while away
  link::ReceiveHandler receiveHandler_;
  link::HangupHandler hangupHandler_;
  std::function<void(Instant)> reopenHandler_;
  bool receiving_ = true;
  bool closed_ = false;
  std::optional<link::Hangup> hangup_;
  std::uint64_t reopens_ = 0;
  std::string lastAttempt_;
  std::unique_ptr<DirectoryWatch> watch_;
  std::unique_ptr<PeriodicTimer> retry_;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
};

}  // namespace director::io

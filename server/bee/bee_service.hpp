// SPDX-License-Identifier: MIT
/// @file
/// @brief The bee as a service: one bee on a 60 Hz animation engine, and
///        the per-client rules of the line protocol (docs/bee-protocol.md),
///        with no sockets, so they are tested without a network.
///
/// Each line a client sends gets exactly one reply line: "ok" or
/// "error <reason>" (at most kMaxReason bytes of printable text: what the
/// reason quotes of the line has its control bytes escaped as \xNN). Nothing else is sent unless
/// the client asked for frames ("frames on"): then every animation frame follows as one JSON line
/// until "frames off". "quit" stops the bee, is answered "ok", and ends that client's connection
/// (the service goes on for others).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "core/creatures/animation.hpp"
#include "core/creatures/bee.hpp"
#include "core/executor.hpp"

namespace director::beeserver {

/// The longest reason an error reply carries (printable text, cut with "...").
inline constexpr std::size_t kMaxReason = 300;

struct ClientState {
  bool frames = false;   ///< wants every animation frame
  bool closing = false;  ///< said quit: close after the reply
  std::uint64_t lines = 0;
  std::uint64_t errors = 0;
};

class BeeService {
 public:
  explicit BeeService(Executor& executor, creatures::BeeConfig config = {});
  ~BeeService();

  /// Starts the animation at 60 Hz (first cycle at `first`).
  void start(Instant first);
  void stop() { animator_.stop(); }

  /// One line from a client (without its newline) → the reply line
  /// without newline ("ok", "error <reason>"), or nothing for a blank or
  /// comment line.
  [[nodiscard]] std::optional<std::string> handle(std::string_view line, ClientState& client);

  /// Receives every frame and its JSON line (the server fans it out).
  void setFrameSink(
      std::function<void(const creatures::AnimationFrame&, const std::string&)> sink) {
    sink_ = std::move(sink);
  }

  /// Sees every line that got a reply, with its reply (`director bee
  /// --log-commands`: what arrived, in order).
  void setCommandLog(std::function<void(std::string_view line, std::string_view reply)> log) {
    commandLog_ = std::move(log);
  }

  creatures::Bee& bee() { return bee_; }
  creatures::Animator& animator() { return animator_; }
  [[nodiscard]] std::uint64_t commands() const { return commands_; }
  [[nodiscard]] std::uint64_t rejected() const { return rejected_; }

 private:
  [[nodiscard]] std::optional<std::string> answer(std::string_view line, ClientState& client);

  Executor& executor_;
  creatures::Bee bee_;
  creatures::Animator animator_;
  std::function<void(const creatures::AnimationFrame&, const std::string&)> sink_;
  std::function<void(std::string_view, std::string_view)> commandLog_;
  std::uint64_t commands_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace director::beeserver

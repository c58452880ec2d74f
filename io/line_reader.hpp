// SPDX-License-Identifier: MIT
/// @file
/// @brief Lines of text from a file descriptor (standard input) delivered on
///        the real-time runner's thread, as they are typed: the terminal
///        seam of `director live --stdin`.
///
/// A pipe or a terminal is read asynchronously on the runner, so a line is
/// handed over the moment it is complete and nothing blocks. A descriptor
/// epoll cannot watch (a regular file, /dev/null) is read whole at start()
/// and its lines are handed over at once, in order. At end of input `onEnd`
/// runs once. Lines are handed over without their newline (a trailing CR
/// is dropped too); a line longer than kMaxLineBytes is cut there.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "core/status.hpp"
#include "io/runner.hpp"

namespace director::io {

class LineReader {
 public:
  static constexpr std::size_t kMaxLineBytes = 4096;

  /// Reads `fd` (not owned: a duplicate is read, `fd` stays open).
  LineReader(RealtimeRunner& runner, int fd);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  /// Starts reading; `onLine` sees each line, `onEnd` the end of input (or
  /// the read error that ended it, as a Status).
  Status start(std::function<void(std::string line)> onLine,
               std::function<void(const Status&)> onEnd = {});
  /// Stops reading (no handler runs after this).
  void stop();
  [[nodiscard]] std::uint64_t lines() const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace director::io

// SPDX-License-Identifier: MIT
/// @file
/// @brief Records a client session to a body-data file
///        (docs/bodydata-format.md): `director record` and
///        `director client --record`.
///
/// The recorder sits between a BodyModelClient and the application's
/// handlers: it writes the header when WELCOME arrives (rig, subject and
/// midnight come from the server), then every CALIBRATION and DATA as it
/// was on the wire with its receive instant, and the server's closing
/// ERROR. Entries are flushed to stable storage once a second.
#pragma once

#include <filesystem>
#include <memory>

#include "core/bms/client_session.hpp"
#include "core/executor.hpp"
#include "server/recording_file.hpp"

namespace director::server {

class SessionRecorder {
 public:
  /// `header` holds what the recorder knows (source, parts, rate, mode,
  /// created-by, started-utc); keys it sets win over the server's rig and
  /// subject. The file is created at once, so a bad path fails here.
  static std::unique_ptr<SessionRecorder> create(Executor& executor,
                                                 const std::filesystem::path& path,
                                                 framing::TextHeader header, Status& status);

  /// Handlers that record and then call `next`'s.
  [[nodiscard]] bms::ClientSession::Handlers wrap(bms::ClientSession::Handlers next);
  /// Flushes and closes the file.
  Status close();
  ~SessionRecorder() { (void)close(); }

  [[nodiscard]] const Status& status() const { return status_; }
  [[nodiscard]] std::uint64_t records() const { return records_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  SessionRecorder(Executor& executor, std::filesystem::path path, framing::TextHeader header)
      : executor_(executor), path_(std::move(path)), header_(std::move(header)), sync_(executor) {}
  void append(Instant at, const bytes::Bytes& message);

  Executor& executor_;
  std::filesystem::path path_;
  framing::TextHeader header_;
  std::unique_ptr<RecordingWriter> writer_;
  PeriodicTimer sync_;
  Status status_;
  std::uint64_t records_ = 0;
};

}  // namespace director::server

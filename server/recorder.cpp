// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements recorder.hpp: Records a client session to a body-data file
///        (docs/bodydata-format.md).
#include "server/recorder.hpp"

namespace director::server {

std::unique_ptr<SessionRecorder> SessionRecorder::create(Executor& executor,
                                                         const std::filesystem::path& path,
                                                         framing::TextHeader header,
                                                         Status& status) {
  // Create the file now so a bad path is reported before connecting; it is
  // rewritten with the server's rig, subject and midnight at WELCOME.
  auto probe = RecordingWriter::create(path, header, status);
  if (!probe) return nullptr;
  status = probe->close();
  if (!status) return nullptr;
  return std::unique_ptr<SessionRecorder>(new SessionRecorder(executor, path, std::move(header)));
}

bms::ClientSession::Handlers SessionRecorder::wrap(bms::ClientSession::Handlers next) {
  bms::ClientSession::Handlers h;
  h.welcome = [this, then = next.welcome](const bms::Welcome& w) {
    framing::TextHeader header = header_;
    header.emplace("rig", w.rig);  // emplace: the recorder's own keys win
    header.emplace("subject", w.subject);
    header.emplace("midnight-at", std::to_string(w.midnightAt.time_since_epoch().count()));
    header.emplace("model-rate-mhz", std::to_string(w.modelRateMilliHz));
    header.emplace("protocol", std::to_string(w.version));
    header.emplace("session", std::to_string(w.sessionId));
    writer_ = RecordingWriter::create(path_, header, status_);
    if (writer_)
      sync_.startHz(executor_.now() + std::chrono::seconds(1), 1.0, [this](std::int64_t, Instant) {
        if (writer_) (void)writer_->sync();
      });
    if (then) then(w);
  };
  h.calibration = [this, then = next.calibration](const bms::Calibration& c) {
    append(executor_.now(), bms::encode(c));
    if (then) then(c);
  };
  h.sample = [this, then = next.sample](const bms::BodySample& s) {
    append(s.receivedAt, bms::encode(s.record));
    ++records_;
    if (then) then(s);
  };
  h.serverError = [this, then = next.serverError](const bms::ErrorMessage& e) {
    append(executor_.now(), bms::encode(e));
    if (then) then(e);
  };
  h.ended = next.ended;
  return h;
}

void SessionRecorder::append(Instant at, const bytes::Bytes& message) {
  if (!writer_ || !status_) return;
  status_ = writer_->append(at, message);
}

Status SessionRecorder::close() {
  sync_.stop();
  if (writer_) {
    const Status s = writer_->close();
    if (status_) status_ = s;
  }
  return status_;
}

}  // namespace director::server

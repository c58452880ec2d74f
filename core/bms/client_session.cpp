// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements client_session.hpp: The client side of a BMS session without I/O, and the
///        three levels of access of the Body Model Client (thesis 4.1).
#include "core/bms/client_session.hpp"

#include <cmath>
#include <limits>

#include "core/bms/values.hpp"

namespace director::bms {
namespace {

bool isAngle(const body::Field& f) {
  return f.kind == body::FieldKind::Angle || f.kind == body::FieldKind::TorsoEuler;
}

/// § 10: angle differences wrap to (-180, 180].
double wrapDegrees(double d) {
  if (!std::isfinite(d)) return d;
  d = std::fmod(d, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

}  // namespace

std::string_view levelName(Level level) {
  switch (level) {
    case Level::Raw:
      return "raw";
    case Level::Velocity:
      return "velocity";
    case Level::Acceleration:
      return "acceleration";
  }
  return "raw";
}

std::optional<Level> parseLevel(std::string_view name) {
  for (Level l : {Level::Raw, Level::Velocity, Level::Acceleration}) {
    if (name == levelName(l)) return l;
  }
  return std::nullopt;
}

const std::vector<double>& BodySample::values(Level level) const {
  switch (level) {
    case Level::Raw:
      return raw;
    case Level::Velocity:
      return velocity;
    case Level::Acceleration:
      return acceleration;
  }
  return raw;
}

std::optional<double> BodySample::value(const body::Field& field, Level level) const {
  const auto& v = values(level);
  const auto i = indexOf(record.mask, field);
  if (!i || *i >= v.size()) return std::nullopt;
  return v[*i];
}

std::optional<double> BodySample::angleDeg(body::Dof dof, Level level) const {
  return value(body::Field{body::FieldKind::Angle, static_cast<std::uint8_t>(dof), 0}, level);
}

body::BodyFrame BodySample::frame(Level level) const {
  body::BodyFrame f = nanFrame();
  f.sequence = record.frameSequence;
  f.updatedAt = record.modelUpdatedAt;
  f.stale = record.stale;
  const auto& v = values(level);
  std::size_t i = 0;
  forEachField(record.mask, [&](body::Part, const body::Field& field) {
    if (i < v.size()) body::setFieldValue(f, field, v[i]);
    ++i;
  });
  return f;
}

void Differentiator::reset() {
  mask_ = 0;
  last_.reset();
  previousAt_.reset();
}

BodySample Differentiator::make(DataRecord record, Instant receivedAt) {
  if (record.mask != mask_) reset();
  mask_ = record.mask;
  BodySample s;
  s.raw = dequantizeValues(record.mask, record.values);
  s.receivedAt = receivedAt;
  s.timing.modelUpdated = record.modelUpdatedAt;
  s.timing.sentToClient = record.sentAt;
  s.timing.clientReceived = receivedAt;
  const Instant at = record.modelUpdatedAt;

  if (last_ && (last_->frame == record.frameSequence || at <= last_->at)) {
    // A repeated update (two POLLs between updates): same derivatives.
    s.velocity = last_->velocity;
    s.acceleration = last_->acceleration;
  } else if (last_) {
    const double h = toSeconds(at - last_->at);
    std::vector<bool> angle;
    forEachField(record.mask,
                 [&](body::Part, const body::Field& f) { angle.push_back(isAngle(f)); });
    s.velocity.resize(s.raw.size());
    for (std::size_t i = 0; i < s.raw.size(); ++i) {
      double d = s.raw[i] - last_->raw[i];
      if (angle[i]) d = wrapDegrees(d);
      s.velocity[i] = d / h;
    }
    if (!last_->velocity.empty() && previousAt_) {
      const double span = h + toSeconds(last_->at - *previousAt_);
      s.acceleration.resize(s.raw.size());
      for (std::size_t i = 0; i < s.raw.size(); ++i) {
        s.acceleration[i] = 2.0 * (s.velocity[i] - last_->velocity[i]) / span;
      }
    }
    previousAt_ = last_->at;
  }
  if (!last_ || last_->frame != record.frameSequence) {
    last_ = Point{record.frameSequence, at, s.raw, s.velocity, s.acceleration};
  }
  s.record = std::move(record);
  return s;
}

ClientSession::ClientSession(SessionConfig config, Handlers handlers)
    : requested_(config), handlers_(std::move(handlers)) {}

bytes::Bytes ClientSession::hello() const {
  return encode(Hello{kProtocolVersion, requested_});
}

bytes::Bytes ClientSession::configure(const SessionConfig& config) {
  requested_ = config;
  return encode(Configure{config});
}

bytes::Bytes ClientSession::poll() {
  return encode(Poll{});
}

void ClientSession::onBytes(bytes::ByteSpan data, Instant receivedAt) {
  if (ended_) return;
  decoder_.feed(data);
  ServerMessage message;
  for (;;) {
    const auto step = decoder_.next(message);
    if (step == ClientSideDecoder::Step::NeedMore) return;
    if (step == ClientSideDecoder::Step::Error) {
      const DecodeError& e = *decoder_.error();
      end(Status(Errc::Protocol, "server sent " + std::string(errorCodeName(e.code)) + " data: " +
                                     e.reason + " (at byte " + std::to_string(e.offset) + ")"));
      return;
    }
    handle(message, receivedAt);
    if (ended_) return;
  }
}

void ClientSession::handle(ServerMessage& message, Instant receivedAt) {
  if (auto* error = std::get_if<ErrorMessage>(&message)) {
    serverError_ = *error;
    if (handlers_.serverError) handlers_.serverError(*error);
    end(Status(Errc::Closed, "server closed the session (" +
                                 std::string(errorCodeName(error->code)) + "): " + error->reason));
    return;
  }
  if (auto* welcome = std::get_if<Welcome>(&message)) {
    if (welcome_) return end(Status(Errc::Protocol, "server sent a second WELCOME"));
    if (welcome->version > kProtocolVersion) {
      return end(Status(Errc::Protocol,
                        "server chose protocol version " + std::to_string(welcome->version) +
                            "; this client speaks up to " + std::to_string(kProtocolVersion)));
    }
    welcome_ = *welcome;
    if (handlers_.welcome) handlers_.welcome(*welcome_);
    return;
  }
  if (!welcome_) return end(Status(Errc::Protocol, "server sent data before WELCOME"));
  if (auto* calibration = std::get_if<Calibration>(&message)) {
    calibration_ = std::move(*calibration);
    differentiator_.reset();
    ++stats_.calibrations;
    if (handlers_.calibration) handlers_.calibration(*calibration_);
    return;
  }
  auto& record = std::get<DataRecord>(message);
  if (!calibration_) return end(Status(Errc::Protocol, "server sent DATA before CALIBRATION"));
  if (record.mask != calibration_->config.mask) {
    return end(Status(Errc::Protocol, "DATA for parts " + partList(record.mask) +
                                          " after a CALIBRATION for " +
                                          partList(calibration_->config.mask)));
  }
  ++stats_.records;
  if (record.recordSequence > lastRecord_ + 1) {  // record sequences start at 1
    stats_.recordsMissed += record.recordSequence - lastRecord_ - 1;
  }
  lastRecord_ = record.recordSequence;
  latest_ = differentiator_.make(std::move(record), receivedAt);
  if (handlers_.sample) handlers_.sample(*latest_);
}

void ClientSession::end(Status status) {
  if (ended_) return;
  ended_ = true;
  if (handlers_.ended) handlers_.ended(status);
}

}  // namespace director::bms

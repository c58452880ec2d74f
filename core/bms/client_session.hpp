// SPDX-License-Identifier: MIT
/// @file
/// @brief The client side of a BMS session without I/O, and the three
///        levels of access of the Body Model Client (thesis 4.1): raw
///        values, first derivative, second derivative.
///
/// The network client and the data-file client (server/client.hpp) both
/// feed server bytes into a ClientSession, so every mode checks the
/// protocol the same way and produces the same BodySample. Derivatives are
/// computed here, not on the wire (protocol § 10).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "core/bms/wire.hpp"
#include "core/body/layout.hpp"
#include "core/status.hpp"
#include "core/timing.hpp"

namespace director::bms {

/// Thesis 4.1: "raw data level; derivative of data (velocities); and
/// second derivative of data (acceleration)".
enum class Level : std::uint8_t { Raw, Velocity, Acceleration };
[[nodiscard]] std::string_view levelName(Level level);  ///< "raw", "velocity", "acceleration"
[[nodiscard]] std::optional<Level> parseLevel(std::string_view name);

/// One DATA record, decoded, with its derivatives and timing.
struct BodySample {
  DataRecord record;  ///< as received (quantised values, sequences, instants)
  /// Per value of record.mask, data order: cm, degrees, unit-vector
  /// components; velocity per second, acceleration per second squared.
  std::vector<double> raw;
  std::vector<double> velocity;      ///< empty until the second distinct update
  std::vector<double> acceleration;  ///< empty until the third
  Instant receivedAt{};
  /// modelUpdated and sentToClient from the server, clientReceived here.
  /// Differences are latencies only when the clocks are shared (one machine).
  DeliveryTiming timing;

  [[nodiscard]] const std::vector<double>& values(Level level) const;
  /// The value of `field` at `level`; nullopt if its part is not in the
  /// record or the level is not available yet.
  [[nodiscard]] std::optional<double> value(const body::Field& field,
                                            Level level = Level::Raw) const;
  [[nodiscard]] std::optional<double> angleDeg(body::Dof dof, Level level = Level::Raw) const;
  /// The sample as a body frame at `level` (NaN outside the record's mask).
  [[nodiscard]] body::BodyFrame frame(Level level = Level::Raw) const;
};

/// Turns successive records into samples with derivatives (protocol § 10).
class Differentiator {
 public:
  [[nodiscard]] BodySample make(DataRecord record, Instant receivedAt);
  void reset();

 private:
  struct Point {
    std::uint32_t frame;
    Instant at;
    std::vector<double> raw;
    std::vector<double> velocity;
    std::vector<double> acceleration;
  };
  body::PartMask mask_ = 0;
  std::optional<Point> last_;
  std::optional<Instant> previousAt_;  ///< instant of the record before last_
};

struct ClientStats {
  std::uint64_t records = 0;        ///< DATA records received
  std::uint64_t recordsMissed = 0;  ///< gaps in the record sequence: dropped by the server
  std::uint64_t calibrations = 0;
};

/// The client's protocol state: what to send, and what the server's bytes
/// mean. It checks the order the protocol promises (WELCOME, then
/// CALIBRATION, then DATA of the calibration's mask) and ends the session
/// on any violation.
class ClientSession {
 public:
  struct Handlers {
    std::function<void(const Welcome&)> welcome;
    std::function<void(const Calibration&)> calibration;
    std::function<void(const BodySample&)> sample;
    /// The session is over: the server's ERROR (code Closed, its reason) or
    /// a protocol violation (code Protocol). Called once.
    std::function<void(const Status&)> ended;
    /// The server's ERROR message itself, just before `ended` (recorders keep it).
    std::function<void(const ErrorMessage&)> serverError;
  };

  ClientSession(SessionConfig config, Handlers handlers);

  [[nodiscard]] bytes::Bytes hello() const;
  /// CONFIGURE bytes; the new configuration applies from the CALIBRATION
  /// that answers it.
  [[nodiscard]] bytes::Bytes configure(const SessionConfig& config);
  [[nodiscard]] static bytes::Bytes poll();

  /// Bytes from the server that arrived at `receivedAt`.
  void onBytes(bytes::ByteSpan data, Instant receivedAt);
  /// Ends the session for a reason outside the protocol (the connection
  /// was lost); `ended` is called with `status` unless it already ended.
  void abort(Status status) { end(std::move(status)); }

  [[nodiscard]] const std::optional<Welcome>& welcome() const { return welcome_; }
  [[nodiscard]] const std::optional<Calibration>& calibration() const { return calibration_; }
  [[nodiscard]] const std::optional<BodySample>& latest() const { return latest_; }
  [[nodiscard]] const SessionConfig& requested() const { return requested_; }
  [[nodiscard]] const ClientStats& stats() const { return stats_; }
  [[nodiscard]] bool ended() const { return ended_; }
  /// The ERROR the server ended the session with, if it did.
  [[nodiscard]] const std::optional<ErrorMessage>& serverError() const { return serverError_; }

 private:
  void handle(ServerMessage& message, Instant receivedAt);
  void end(Status status);

  SessionConfig requested_;
  Handlers handlers_;
  ClientSideDecoder decoder_;
  Differentiator differentiator_;
  std::optional<Welcome> welcome_;
  std::optional<Calibration> calibration_;
  std::optional<BodySample> latest_;
  std::optional<ErrorMessage> serverError_;
  std::uint32_t lastRecord_ = 0;
  ClientStats stats_;
  bool ended_ = false;
};

}  // namespace director::bms

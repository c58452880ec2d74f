// SPDX-License-Identifier: MIT
/// @file
/// @brief The Body Model Client of thesis 4.1: one interface, three modes
///        (asynchronous stream, polled, data file), three levels of access
///        (raw, first and second derivative, in every BodySample).
///
/// An application picks its mode by configuration only: the same handlers
/// receive the same BodySamples whether they come from a server over TCP
/// or from a recording. In data-file mode the recording is served by an
/// in-process PlaybackSource and bms::ServerSession — the very code a
/// server runs — so a file client behaves exactly like a network client of
/// `director play`: stream records at the client's rate, POLL answered with
/// the update current on the file's timeline.
#pragma once

#include <memory>
#include <string>

#include "core/bms/client_session.hpp"
#include "io/runner.hpp"

namespace director::server {

enum class ClientMode { Stream, Polled, DataFile };
[[nodiscard]] std::string_view clientModeName(
    ClientMode mode);  ///< "stream", "polled", "data-file"

struct ClientOptions {
  /// The server, "HOST:PORT" (a name or an IP address).
  std::string connect = "127.0.0.1:7700";
  /// A body-data recording; when set, the client is in data-file mode and
  /// `connect` is not used.
  std::string file;
  /// Parts, rate and stream/polled: sent to the server (or to the file's
  /// in-process session).
  bms::SessionConfig config{body::kMaskAll, 50'000, bms::Mode::Stream};
  /// Data-file mode: 1 as recorded, n n× faster, 0 as fast as the
  /// application takes the records.
  double fileSpeed = 1.0;
  /// Stream and polled modes: the session ends (Errc::Timeout, `ended`) if
  /// no WELCOME has arrived this long after open() (resolving, connecting
  /// and the handshake together), or if nothing at all arrives from the
  /// server for `idleTimeout` once it has welcomed us. Zero: no limit.
  Duration handshakeTimeout = std::chrono::seconds(5);
  Duration idleTimeout{};
  /// SO_RCVBUF of the connection (0: the OS default, which grows with the
  /// window). What this buffer holds a client that pauses reads stale
  /// when it resumes; the server drops the oldest records beyond it
  /// (docs/limits.md).
  int receiveBufferBytes = 64 * 1024;
};

/// Splits "HOST:PORT" (the last colon; "[::1]:7700" for IPv6); nullopt with
/// `error` set if it is not that. Port 0 (a listener's "any free port")
/// only with `allowAnyPort`.
[[nodiscard]] std::optional<std::pair<std::string, std::uint16_t>> parseEndpoint(
    std::string_view text, std::string* error, bool allowAnyPort = false);

class BodyModelClient {
 public:
  /// welcome, calibration, sample, ended (once: the server's ERROR, the end
  /// of a recording, a protocol violation or a lost connection).
  using Handlers = bms::ClientSession::Handlers;

  /// Connects (asynchronously: failures arrive through `ended`) or opens the
  /// recording (failures in `status`, e.g. a file that is not a recording).
  static std::unique_ptr<BodyModelClient> open(io::RealtimeRunner& runner,
                                               const ClientOptions& options, Handlers handlers,
                                               Status& status);
  virtual ~BodyModelClient() = default;

  [[nodiscard]] virtual ClientMode mode() const = 0;
  /// Asks for one record with the newest state (polled mode; in stream mode
  /// an extra record).
  virtual void poll() = 0;
  /// Changes parts, rate and mode mid-session; the CALIBRATION that answers
  /// marks where the new configuration starts.
  virtual void reconfigure(const bms::SessionConfig& config) = 0;
  /// Ends the session quietly (no `ended` call).
  virtual void close() = 0;
  /// Protocol state: welcome(), calibration(), latest() sample, stats().
  [[nodiscard]] virtual const bms::ClientSession& session() const = 0;
  /// "127.0.0.1:7700" or the recording's path.
  [[nodiscard]] virtual std::string source() const = 0;
  /// Data-file mode: the recording is damaged part way and the session
  /// ended at the damage (`ended` says where). False otherwise.
  [[nodiscard]] virtual bool sourceDamaged() const { return false; }
};

}  // namespace director::server

// SPDX-License-Identifier: MIT
/// @file
/// @brief Serial ports over the network with RFC 2217: a driver's end on a
///        remote port (`rfc2217:HOST:PORT`, a client of ser2net or a
///        terminal server) and an emulator's port served the way ser2net
///        serves one (`rfc2217-server:HOST:PORT`).
///
/// Both run the sans-I/O protocol of core/link/rfc2217.hpp over a TCP
/// connection (TCP_NODELAY), escape 0xFF in data both ways, and keep the
/// Link contract of core/link/link.hpp.
///
/// **Client (`Rfc2217HostEnd`).** `connect` negotiates before it returns:
/// COM-PORT-OPTION, BINARY both ways, then the line settings, no flow
/// control, DTR and RTS on (what opening a local port does), the line- and
/// modem-state masks, and a purge of what the device sent before we came.
/// Every answer is checked: `capabilities()` says what the server took,
/// `setRts`/`setDtr` return Unsupported with the server's reason when it
/// would not drive the line (ser2net does not answer on a port without
/// modem lines, such as a pty), and `connect` fails when the server keeps
/// other line settings than asked (a local tcsetattr failing). Later calls
/// that change the port (setLineSettings, setRts, setDtr, flushInput) wait
/// for the server's answer, up to HostLinkOptions::rfc2217ReplyTimeout
/// (or, once the server has answered the others sent with a request, a
/// quiet 100 ms, or 8 times the first answer's delay, after its last
/// answer), so each returns the server's verdict as a local call would; bytes that
/// arrive meanwhile are delivered in a later task, in order. flushInput is
/// PURGE-DATA (the server's receive buffer): every byte that reached us
/// before the server's answer was sent before the purge and is dropped.
/// The server's line-state notifications count as framing errors (at least
/// one character each); modemStatus() is the last NOTIFY-MODEMSTATE; a
/// FLOWCONTROL-SUSPEND holds our data until RESUME. A server that refuses
/// COM-PORT-OPTION leaves a Telnet data path with no line settings or modem
/// lines, reported by capabilities() and a warning.
///
/// I/O is reactor style (Asio waits for readiness, the end reads and writes
/// the non-blocking socket itself), so that a call waiting for an answer
/// can read the socket without racing an outstanding asynchronous read.
///
/// **Server (`Rfc2217DeviceLink`).** A TcpDeviceLink (one host at a time,
/// device writes paced at the device baud) that speaks RFC 2217: the host's
/// SET-BAUDRATE/DATASIZE/PARITY/STOPSIZE are the host's line settings the
/// device model sees (hostLineSettings(), garbled as on SimWire when they
/// differ from the device's), SET-CONTROL RTS/DTR are its modem lines
/// (modemControl(), onModemControl with their instant), setModemStatus
/// becomes NOTIFY-MODEMSTATE, garbled characters toward the host
/// NOTIFY-LINESTATE framing errors, and PURGE-DATA empties the buffers. A
/// host connecting is a port being opened: RTS and DTR rise; leaving drops
/// them (HUPCL). What the emulated line cannot do is refused by answering
/// the value in use (§2): flow control other than none, BREAK, mark and
/// space parity, 1.5 stop bits, a baud termios has no constant for.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/link/rfc2217.hpp"
#include "io/stream_host_end.hpp"
#include "io/tcp.hpp"

namespace director::io {

class Rfc2217HostEnd final : public detail::StreamHostEnd<boost::asio::ip::tcp::socket> {
 public:
  /// Connects to host:port and negotiates the port at `settings` (blocking,
  /// bounded by the connect and by a few reply timeouts). nullptr with the
  /// reason in `status` if the connection fails or the server keeps other
  /// line settings.
  static std::unique_ptr<Rfc2217HostEnd> connect(RealtimeRunner& runner, const std::string& host,
                                                 std::uint16_t port,
                                                 const link::LineSettings& settings, Status& status,
                                                 const HostLinkOptions& options = {});

  [[nodiscard]] std::string name() const override { return "rfc2217:" + name_; }
  [[nodiscard]] link::Capabilities capabilities() const override;

  Status setLineSettings(const link::LineSettings& settings) override;
  [[nodiscard]] link::LineSettings lineSettings() const override { return settings_; }
  Status setRts(bool asserted) override;
  Status setDtr(bool asserted) override;
  [[nodiscard]] link::ModemControl modemControl() const override { return modem_; }
  [[nodiscard]] std::optional<link::ModemStatus> modemStatus() const override {
    return modemStatus_;
  }
  Status flushInput() override;

  /// What the server said about itself (SIGNATURE), "" if nothing.
  [[nodiscard]] const std::string& serverSignature() const { return signature_; }
  /// Line errors the server reported (NOTIFY-LINESTATE notifications).
  struct LineErrors {
    std::uint64_t framing = 0;
    std::uint64_t parity = 0;
    std::uint64_t overrun = 0;
    std::uint64_t breaks = 0;
  };
  [[nodiscard]] const LineErrors& lineErrors() const { return lineErrors_; }
  [[nodiscard]] const link::rfc2217::ClientProtocol& protocol() const { return protocol_; }

 private:
  Rfc2217HostEnd(RealtimeRunner& runner, std::string name, const link::LineSettings& settings,
                 const HostLinkOptions& options);

  struct Verdict {
    bool supported = false;
    std::string reason;  ///< why not
  };
  struct Held {
    std::vector<std::uint8_t> bytes;
    Instant at;
  };

  [[nodiscard]] std::string peerClosedReason(const std::string& error) const override;
  void transmit(std::span<const std::uint8_t> bytes) override;

  Status handshake(const link::LineSettings& settings);
  /// Sends `requests` and waits for their answers (or the reply timeout);
  /// `answers[i]` is the answer to requests[i], nullopt if none came.
  bool exchange(const std::vector<link::rfc2217::Message>& requests,
                std::vector<std::optional<link::rfc2217::Message>>& answers);
  /// Reads and handles until `done()` or the deadline (asked again after
  /// each read); false if the connection ended.
  bool waitUntil(const std::function<bool()>& done, const std::function<Instant()>& deadline);
  Status setModemLine(bool rts, bool asserted);
  [[nodiscard]] Status refusal(const link::rfc2217::Message& asked,
                               const std::optional<link::rfc2217::Message>& answered) const;

  void send(const std::vector<std::uint8_t>& wire);
  bool flushOutbox(Instant deadline);
  void tryWrite();
  void armWrite();
  void armRead();
  void readAvailable();
  void ingest(std::span<const std::uint8_t> bytes, Instant at);
  void deliverHeld();

  link::rfc2217::ClientProtocol protocol_;
  link::LineSettings settings_;
  link::ModemControl modem_{};
  std::optional<link::ModemStatus> modemStatus_;
  Duration replyTimeout_;
  Verdict lineVerdict_;
  Verdict rtsVerdict_;
  Verdict dtrVerdict_;
  Verdict purgeVerdict_;
  std::string signature_;
  LineErrors lineErrors_;

  bool waiting_ = false;  ///< inside a call waiting for answers
  bool purging_ = false;  ///< data is dropped until the purge is answered
  std::uint64_t purgeId_ = 0;
  bool suspended_ = false;  ///< the server sent FLOWCONTROL-SUSPEND
  bool deliveryPosted_ = false;
  bool writeArmed_ = false;
  std::vector<std::uint8_t> outbox_;
  std::vector<std::uint8_t> heldData_;  ///< written while suspended, not yet encoded
  std::deque<Held> held_;               ///< received while a call waited
  std::vector<std::uint8_t> scratch_;
  std::vector<link::rfc2217::ClientProtocol::Event> events_;
  std::vector<std::uint64_t> awaited_;
  std::vector<std::optional<link::rfc2217::Message>> answered_;
  std::optional<Instant> firstAnswerAt_;  ///< of the exchange in progress
  std::optional<Instant> lastAnswerAt_;
};

class Rfc2217DeviceLink final : public TcpDeviceLink {
 public:
  /// Listens on host:port (port 0: any free port; path() tells which).
  static std::unique_ptr<Rfc2217DeviceLink> listen(RealtimeRunner& runner, const std::string& host,
                                                   std::uint16_t port,
                                                   const link::LineSettings& settings,
                                                   const DeviceLinkOptions& options,
                                                   Status& status);

  [[nodiscard]] std::string name() const override { return "rfc2217-server:" + path(); }
  [[nodiscard]] link::Capabilities capabilities() const override { return {true, true, "rfc2217"}; }
  /// What the connected host set (nullopt until it sets something: the
  /// line is then taken to match the device's).
  [[nodiscard]] std::optional<link::LineSettings> hostLineSettings() const override {
    return hostSettings_;
  }
  /// RTS/DTR as the host drives them: both up while a host is connected
  /// until it says otherwise, both down while none is.
  [[nodiscard]] std::optional<link::ModemControl> modemControl() const override { return modem_; }
  void onModemControl(std::function<void(link::ModemControl, Instant)> handler) override {
    modemHandler_ = std::move(handler);
  }
  void setModemStatus(const link::ModemStatus& status) override;

 private:
  Rfc2217DeviceLink(RealtimeRunner& runner, const link::LineSettings& settings,
                    const DeviceLinkOptions& options, boost::asio::ip::tcp::acceptor acceptor);
  void connectionOpened() override;
  void connectionBytes(std::span<const std::uint8_t> bytes) override;
  void connectionClosed() override;
  void sendToHost(std::span<const std::uint8_t> bytes) override;
  void garbledTowardHost(std::uint64_t characters) override;
  void onRequest(const link::rfc2217::Message& request, std::vector<std::uint8_t>& wire);
  void setModem(link::ModemControl modem);

  std::optional<link::rfc2217::ServerProtocol> protocol_;
  std::optional<link::LineSettings> hostSettings_;
  link::ModemControl modem_{};
  link::ModemStatus status_{};
  std::function<void(link::ModemControl, Instant)> modemHandler_;
  bool suspended_ = false;
  std::vector<std::uint8_t> heldForHost_;  ///< device bytes held while the client suspends us
  std::vector<std::uint8_t> wire_;
  std::vector<link::rfc2217::ServerProtocol::Event> events_;
};

}  // namespace director::io

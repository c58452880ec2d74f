// SPDX-License-Identifier: MIT
/// @file
/// @brief RFC 2217 (Telnet Com Port Control Option) as a sans-I/O codec:
///        the messages, their values, and the client's and the access
///        server's side of a session, on top of core/link/telnet.hpp.
///
/// A client (the driver's end) and an access server (ser2net, or
/// `director emulate --link rfc2217-server:...`) speak Telnet with option 44,
/// COM-PORT-OPTION. The client says WILL, the server DO (RFC 2217 §1); then
/// the client sends commands 0..12 in subnegotiations and the server
/// answers each with the same command plus 100 and "the value in use, which
/// may be different than the value requested" (§2): an answer that differs
/// from the request is the server refusing it. Some servers (ser2net, through
/// gensio) do not answer a value their port refuses at all, so a request
/// without an answer is a refusal too, once the caller stops waiting
/// (`abandon`). The server also notifies line and modem state changes (§4)
/// and may ask the client to suspend and resume sending (§5).
///
/// Values (§2, §3, §4): SET-BAUDRATE 4 bytes in network order; SET-DATASIZE
/// 5..8; SET-PARITY 1 none, 2 odd, 3 even, 4 mark, 5 space; SET-STOPSIZE 1,
/// 2, 3 = 1.5; value 0 of any of these asks for the current value.
/// SET-CONTROL packs five settings in one value space (flow control out,
/// BREAK, DTR, RTS, flow control in): `controlGroup` tells which one a value
/// belongs to, and an answer goes with the request of its group.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/link/link.hpp"
#include "core/link/telnet.hpp"

namespace director::link::rfc2217 {

/// The server answers command N as N + 100 (§2).
inline constexpr std::uint8_t kServerOffset = 100;

enum class Command : std::uint8_t {
  Signature = 0,
  SetBaudRate = 1,
  SetDataSize = 2,
  SetParity = 3,
  SetStopSize = 4,
  SetControl = 5,
  NotifyLineState = 6,
  NotifyModemState = 7,
  FlowControlSuspend = 8,
  FlowControlResume = 9,
  SetLineStateMask = 10,
  SetModemStateMask = 11,
  PurgeData = 12,
};
inline constexpr std::uint8_t kLastCommand = 12;

/// "SET-BAUDRATE", ... as the RFC spells them.
[[nodiscard]] std::string_view commandName(Command command);

/// SET-CONTROL values (§3).
namespace control {
inline constexpr std::uint8_t kRequestFlow = 0;
inline constexpr std::uint8_t kFlowNone = 1;
inline constexpr std::uint8_t kFlowXonXoff = 2;
inline constexpr std::uint8_t kFlowHardware = 3;
inline constexpr std::uint8_t kRequestBreak = 4;
inline constexpr std::uint8_t kBreakOn = 5;
inline constexpr std::uint8_t kBreakOff = 6;
inline constexpr std::uint8_t kRequestDtr = 7;
inline constexpr std::uint8_t kDtrOn = 8;
inline constexpr std::uint8_t kDtrOff = 9;
inline constexpr std::uint8_t kRequestRts = 10;
inline constexpr std::uint8_t kRtsOn = 11;
inline constexpr std::uint8_t kRtsOff = 12;
inline constexpr std::uint8_t kRequestInboundFlow = 13;
inline constexpr std::uint8_t kInboundFlowNone = 14;
inline constexpr std::uint8_t kInboundXonXoff = 15;
inline constexpr std::uint8_t kInboundHardware = 16;
inline constexpr std::uint8_t kFlowDcd = 17;
inline constexpr std::uint8_t kInboundFlowDtr = 18;
inline constexpr std::uint8_t kFlowDsr = 19;
}  // namespace control

/// The setting a SET-CONTROL value belongs to.
enum class ControlGroup : std::uint8_t { OutboundFlow, Break, Dtr, Rts, InboundFlow };
[[nodiscard]] std::optional<ControlGroup> controlGroup(std::uint8_t value);
/// True for the values that only ask (0, 4, 7, 10, 13).
[[nodiscard]] bool isControlQuery(std::uint8_t value);

/// NOTIFY-LINESTATE / SET-LINESTATE-MASK bits (§4).
namespace linestate {
inline constexpr std::uint8_t kTimeoutError = 0x80;
inline constexpr std::uint8_t kShiftRegisterEmpty = 0x40;
inline constexpr std::uint8_t kHoldingRegisterEmpty = 0x20;
inline constexpr std::uint8_t kBreakDetect = 0x10;
inline constexpr std::uint8_t kFramingError = 0x08;
inline constexpr std::uint8_t kParityError = 0x04;
inline constexpr std::uint8_t kOverrunError = 0x02;
inline constexpr std::uint8_t kDataReady = 0x01;
}  // namespace linestate

/// NOTIFY-MODEMSTATE / SET-MODEMSTATE-MASK bits (§4).
namespace modemstate {
inline constexpr std::uint8_t kCarrierDetect = 0x80;
inline constexpr std::uint8_t kRingIndicator = 0x40;
inline constexpr std::uint8_t kDsr = 0x20;
inline constexpr std::uint8_t kCts = 0x10;
inline constexpr std::uint8_t kDeltaCarrierDetect = 0x08;
inline constexpr std::uint8_t kTrailingEdgeRing = 0x04;
inline constexpr std::uint8_t kDeltaDsr = 0x02;
inline constexpr std::uint8_t kDeltaCts = 0x01;
}  // namespace modemstate

/// PURGE-DATA values (§3): the access server's buffers.
namespace purge {
inline constexpr std::uint8_t kReceiveBuffer = 1;   ///< data from the device not yet sent to us
inline constexpr std::uint8_t kTransmitBuffer = 2;  ///< data from us not yet sent to the device
inline constexpr std::uint8_t kBothBuffers = 3;
}  // namespace purge

/// One COM-PORT-OPTION subnegotiation.
struct Message {
  Command command = Command::Signature;
  bool fromServer = false;  ///< carried command + 100
  std::vector<std::uint8_t> value;
  friend bool operator==(const Message&, const Message&) = default;
};

/// Parses the parameters of IAC SB COM-PORT-OPTION ... IAC SE (already
/// unescaped). nullopt, with the reason in `why`, for an unknown command or
/// a value of the wrong length.
[[nodiscard]] std::optional<Message> parseMessage(std::span<const std::uint8_t> parameters,
                                                  std::string* why = nullptr);
/// IAC SB COM-PORT-OPTION <code> <value, 255 doubled> IAC SE.
void appendMessage(std::vector<std::uint8_t>& wire, const Message& message);
/// "SET-BAUDRATE 115200", "SET-CONTROL RTS ON", "PURGE-DATA receive", ...
[[nodiscard]] std::string describe(const Message& message);

// --- values ---------------------------------------------------------------
[[nodiscard]] Message setBaudRate(std::uint32_t baud);  ///< 0 asks for the current one
[[nodiscard]] Message setDataSize(std::uint8_t bits);
[[nodiscard]] Message setParity(Parity parity);
[[nodiscard]] Message setStopSize(std::uint8_t stopBits);
[[nodiscard]] Message setControl(std::uint8_t value);
[[nodiscard]] Message purgeData(std::uint8_t which);
[[nodiscard]] Message setLineStateMask(std::uint8_t mask);
[[nodiscard]] Message setModemStateMask(std::uint8_t mask);
/// The server's answer to `request`, carrying `value` (the value in use).
[[nodiscard]] Message answer(Command command, std::vector<std::uint8_t> value);

[[nodiscard]] std::optional<std::uint32_t> baudOf(std::span<const std::uint8_t> value);
/// 1 none, 2 odd, 3 even; mark (4) and space (5) have no link::Parity: nullopt.
[[nodiscard]] std::optional<Parity> parityOf(std::uint8_t value);
[[nodiscard]] std::uint8_t parityValue(Parity parity);
/// 1 or 2; 1.5 (3) has no LineSettings form: nullopt.
[[nodiscard]] std::optional<std::uint8_t> stopBitsOf(std::uint8_t value);
[[nodiscard]] ModemStatus modemStatusOf(std::uint8_t state);
/// The NOTIFY-MODEMSTATE byte for `now`, with the delta bits against `before`.
[[nodiscard]] std::uint8_t modemStateByte(const ModemStatus& now, const ModemStatus& before);

/// The four configuration requests of `line`, in §2's recommended order.
[[nodiscard]] std::vector<Message> lineRequests(const LineSettings& line);
/// Applies one configuration answer to `line` (false if it is not one or
/// carries a value LineSettings cannot hold).
bool applyAnswer(const Message& answer, LineSettings& line);

/// Where COM-PORT-OPTION stands on a connection.
enum class ComPortState : std::uint8_t { Negotiating, Agreed, Refused };

/// The client side of a session, without I/O or clock.
class ClientProtocol {
 public:
  /// A request waiting for its answer.
  struct Pending {
    std::uint64_t id = 0;
    Message request;
  };

  struct Event {
    enum class Kind : std::uint8_t {
      Data,            ///< `bytes`: from the device
      Answer,          ///< `id`, `request`, `message` (the answer), `accepted`
      Unsolicited,     ///< `message`: an answer to nothing we asked (a change made elsewhere)
      LineState,       ///< `state`: a NOTIFY-LINESTATE byte
      ModemState,      ///< `state`: a NOTIFY-MODEMSTATE byte
      Suspend,         ///< the server asks us to stop sending data (FLOWCONTROL-SUSPEND)
      Resume,          ///< ... and to go on (FLOWCONTROL-RESUME)
      ComPortAgreed,   ///< the server said DO COM-PORT-OPTION
      ComPortRefused,  ///< the server said DONT: a plain Telnet data path
      Malformed,       ///< `text`: a COM-PORT-OPTION message we could not read (counted)
    };
    Kind kind = Kind::Data;
    std::vector<std::uint8_t> bytes;
    std::uint64_t id = 0;
    Message request;
    Message message;
    bool accepted = false;
    std::uint8_t state = 0;
    std::string text;
  };

  struct Counters {
    std::uint64_t requests = 0;
    std::uint64_t answers = 0;
    std::uint64_t refused = 0;    ///< answered with another value
    std::uint64_t abandoned = 0;  ///< never answered (the caller gave up)
    std::uint64_t unsolicited = 0;
    std::uint64_t malformed = 0;
  };

  /// `signature`: what we answer when the server asks for ours (§2).
  explicit ClientProtocol(std::string signature = "Director");

  /// The opening: WILL COM-PORT-OPTION, DO BINARY, WILL BINARY, and SGA
  /// both ways (RFC 858: no go-aheads on a full-duplex byte stream).
  void open(std::vector<std::uint8_t>& wire);
  [[nodiscard]] ComPortState comPort() const { return comPort_; }

  /// Sends a request (a command 1..12, or a SIGNATURE query) and keeps it
  /// until its answer; returns its id.
  std::uint64_t send(const Message& request, std::vector<std::uint8_t>& wire);
  /// Sends a message nobody waits for the answer to (ser2net meets the
  /// masks with a notification instead); an answer that comes is Unsolicited.
  void sendUnawaited(const Message& message, std::vector<std::uint8_t>& wire);
  [[nodiscard]] const std::deque<Pending>& pending() const { return pending_; }
  [[nodiscard]] bool isPending(std::uint64_t id) const;
  /// Gives up on a request (no answer in time): counted, forgotten.
  void abandon(std::uint64_t id);

  /// Decodes what the server sent; events in stream order, Telnet answers
  /// and our signature (if asked for) appended to `wire`.
  void receive(std::span<const std::uint8_t> bytes, std::vector<Event>& events,
               std::vector<std::uint8_t>& wire);
  /// Data for the device, escaped (and CR NUL in NVT mode).
  void encodeData(std::span<const std::uint8_t> data, std::vector<std::uint8_t>& wire) const {
    telnet_.encodeData(data, wire);
  }

  [[nodiscard]] const Counters& counters() const { return counters_; }
  [[nodiscard]] const telnet::Counters& telnetCounters() const { return telnet_.counters(); }
  [[nodiscard]] const telnet::Endpoint& telnet() const { return telnet_; }

 private:
  void onComPortMessage(std::span<const std::uint8_t> parameters, std::vector<Event>& events,
                        std::vector<std::uint8_t>& wire);

  telnet::Endpoint telnet_;
  std::string signature_;
  ComPortState comPort_ = ComPortState::Negotiating;
  std::deque<Pending> pending_;
  std::uint64_t nextId_ = 1;
  Counters counters_;
  std::vector<telnet::Event> scratch_;
};

/// The access server's side of a session, without I/O or clock.
class ServerProtocol {
 public:
  struct Event {
    enum class Kind : std::uint8_t {
      Data,           ///< `bytes`: from the host, for the device
      Request,        ///< `message`: a command 1..5 or 12 to act on and answer (`reply`)
      Suspend,        ///< the client asks us to stop sending it data
      Resume,         ///< ... and to go on
      ComPortAgreed,  ///< the client said WILL COM-PORT-OPTION
      ComPortEnded,   ///< the client said WONT
      Malformed,      ///< `text`
    };
    Kind kind = Kind::Data;
    std::vector<std::uint8_t> bytes;
    Message message;
    std::string text;
  };

  explicit ServerProtocol(std::string signature = "Director emulator");

  /// The opening, as ser2net sends it: WILL/DO BINARY, WILL/DO SGA, DO
  /// COM-PORT-OPTION.
  void open(std::vector<std::uint8_t>& wire);
  [[nodiscard]] ComPortState comPort() const { return comPort_; }

  /// Decodes what the client sent. SIGNATURE, the masks and NOTIFY-*
  /// queries are answered here; the rest become Request events.
  void receive(std::span<const std::uint8_t> bytes, std::vector<Event>& events,
               std::vector<std::uint8_t>& wire);
  /// Answers a request with the value in use.
  void reply(Command command, std::vector<std::uint8_t> value, std::vector<std::uint8_t>& wire);

  /// The modem lines the device drives now: a NOTIFY-MODEMSTATE if they
  /// changed under the client's mask (§4).
  void modemState(const ModemStatus& status, std::vector<std::uint8_t>& wire);
  /// Line errors seen: a NOTIFY-LINESTATE of the bits the mask lets through.
  void lineState(std::uint8_t bits, std::vector<std::uint8_t>& wire);

  void encodeData(std::span<const std::uint8_t> data, std::vector<std::uint8_t>& wire) const {
    telnet_.encodeData(data, wire);
  }
  [[nodiscard]] const telnet::Counters& telnetCounters() const { return telnet_.counters(); }
  [[nodiscard]] std::uint64_t malformed() const { return malformed_; }

 private:
  void onComPortMessage(std::span<const std::uint8_t> parameters, std::vector<Event>& events,
                        std::vector<std::uint8_t>& wire);

  telnet::Endpoint telnet_;
  std::string signature_;
  ComPortState comPort_ = ComPortState::Negotiating;
  std::uint8_t lineMask_ = 0;
  std::uint8_t modemMask_ = 0xFF;  ///< RFC 2217 §4: every modem line until the client says
  ModemStatus modem_{};
  std::uint64_t malformed_ = 0;
  std::vector<telnet::Event> scratch_;
};

}  // namespace director::link::rfc2217

// SPDX-License-Identifier: MIT
/// @file
/// @brief Telnet (RFC 854, 855, 856, 1143) as a sans-I/O codec: bytes from
///        the peer in, data and protocol events out; what we send encoded.
///
/// The byte stream of a Telnet connection interleaves data with commands
/// introduced by IAC (255). A data byte 255 travels as IAC IAC (RFC 854,
/// "The NVT printer and keyboard"); IAC WILL/WONT/DO/DONT <option> negotiate
/// options (RFC 854 "Telnet command structure"); IAC SB <option> ... IAC SE
/// carries an option's parameters, with 255 inside doubled again (RFC 855).
/// Without the BINARY option (RFC 856) a bare carriage return travels as
/// CR NUL (RFC 854, "The NVT printer and keyboard"); with it, data is sent
/// as it is apart from IAC doubling.
///
/// Option negotiation follows RFC 1143's Q method: each option has a state
/// for our side ("us": what we WILL do) and for the peer's ("him": what we
/// ask him to DO), each NO, YES, WANTNO or WANTYES with a one-deep queue of
/// the opposite request. It never answers an acknowledgement, so two
/// endpoints cannot loop, whatever each of them does.
///
/// `Endpoint` owns all of it and does no I/O and reads no clock: the caller
/// hands it what arrived and sends what it appends to `wire`.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace director::link::telnet {

// RFC 854 command codes.
inline constexpr std::uint8_t kSe = 240;    ///< end of subnegotiation
inline constexpr std::uint8_t kNop = 241;   ///< no operation
inline constexpr std::uint8_t kDm = 242;    ///< data mark (the data part of a Synch)
inline constexpr std::uint8_t kBrk = 243;   ///< break
inline constexpr std::uint8_t kIp = 244;    ///< interrupt process
inline constexpr std::uint8_t kAo = 245;    ///< abort output
inline constexpr std::uint8_t kAyt = 246;   ///< are you there
inline constexpr std::uint8_t kEc = 247;    ///< erase character
inline constexpr std::uint8_t kEl = 248;    ///< erase line
inline constexpr std::uint8_t kGa = 249;    ///< go ahead
inline constexpr std::uint8_t kSb = 250;    ///< subnegotiation begins
inline constexpr std::uint8_t kWill = 251;  ///< sender wants to / will perform an option
inline constexpr std::uint8_t kWont = 252;  ///< sender refuses to / will stop performing it
inline constexpr std::uint8_t kDo = 253;    ///< sender asks the receiver to perform it
inline constexpr std::uint8_t kDont = 254;  ///< sender asks the receiver to stop
inline constexpr std::uint8_t kIac = 255;   ///< interpret as command

// Options used here.
inline constexpr std::uint8_t kBinary = 0;           ///< RFC 856
inline constexpr std::uint8_t kEcho = 1;             ///< RFC 857
inline constexpr std::uint8_t kSuppressGoAhead = 3;  ///< RFC 858
inline constexpr std::uint8_t kComPortOption = 44;   ///< RFC 2217

/// What one side of an option is doing (RFC 1143 §7).
enum class OptionState : std::uint8_t { No, Yes, WantNo, WantYes };

/// Which side of an option: ours (we WILL it; the peer says DO) or the
/// peer's (he WILLs it; we say DO).
enum class Side : std::uint8_t { Local, Remote };

struct Event {
  enum class Kind : std::uint8_t {
    Data,            ///< `bytes`: data, unescaped (IAC IAC -> 255, CR NUL -> CR)
    Subnegotiation,  ///< `option` and `bytes`: the parameters between IAC SB option and IAC SE
    Command,         ///< `command`: a two-byte command (NOP, BRK, AYT, DM, GA, ...)
    OptionChanged,   ///< `option` on `side` is now `enabled` (or was refused: enabled false)
  };
  Kind kind = Kind::Data;
  std::uint8_t option = 0;
  std::uint8_t command = 0;
  Side side = Side::Local;
  bool enabled = false;
  std::vector<std::uint8_t> bytes;
};

/// What a Telnet stream has cost: the decoder never stops on bad input, it
/// counts and goes on.
struct Counters {
  std::uint64_t dataBytes = 0;        ///< data bytes delivered
  std::uint64_t commands = 0;         ///< two-byte commands received
  std::uint64_t negotiations = 0;     ///< WILL/WONT/DO/DONT received
  std::uint64_t subnegotiations = 0;  ///< complete IAC SB ... IAC SE received
  std::uint64_t protocolErrors = 0;   ///< IAC followed by a byte that cannot follow it here,
                                      ///< a negotiation answering the opposite of our request
  std::uint64_t subnegotiationsDropped =
      0;  ///< longer than kMaxSubnegotiation, or cut by a command
};

/// The longest subnegotiation kept; a longer one is dropped and counted (an
/// RFC 2217 parameter block is at most a few bytes; a signature a line).
inline constexpr std::size_t kMaxSubnegotiation = 1024;

/// Appends `data` to `wire` as a Telnet data stream: 255 doubled; without
/// BINARY (`binary` false) a CR also followed by NUL (RFC 854), which the
/// receiver's decoder removes again, so decode(encode(x)) == x either way.
void appendData(std::vector<std::uint8_t>& wire, std::span<const std::uint8_t> data, bool binary);
/// IAC <verb> <option>.
void appendNegotiation(std::vector<std::uint8_t>& wire, std::uint8_t verb, std::uint8_t option);
/// IAC SB <option> <parameters, 255 doubled> IAC SE (RFC 855).
void appendSubnegotiation(std::vector<std::uint8_t>& wire, std::uint8_t option,
                          std::span<const std::uint8_t> parameters);
/// IAC <command>.
void appendCommand(std::vector<std::uint8_t>& wire, std::uint8_t command);

/// "WILL", "DO", ... for logs and reasons.
[[nodiscard]] std::string verbName(std::uint8_t verb);

/// One Telnet endpoint: decoder, encoder and the option table.
class Endpoint {
 public:
  /// The options this endpoint agrees to when the peer asks: `local[o]`:
  /// we perform option o when told DO; `remote[o]`: we let the peer perform
  /// it when he says WILL. Everything else is refused (DONT / WONT).
  struct Policy {
    std::array<bool, 256> local{};
    std::array<bool, 256> remote{};
  };

  explicit Endpoint(const Policy& policy) : policy_(policy) {}

  /// Asks to enable (or disable) an option on our side (WILL/WONT) or the
  /// peer's (DO/DONT), appending what to send. Asking for what is already
  /// so, or already asked, sends nothing (RFC 1143 §7).
  void request(Side side, std::uint8_t option, bool enable, std::vector<std::uint8_t>& wire);

  [[nodiscard]] OptionState state(Side side, std::uint8_t option) const;
  [[nodiscard]] bool enabled(Side side, std::uint8_t option) const {
    return state(side, option) == OptionState::Yes;
  }

  /// Decodes `bytes` from the peer (any fragment of the stream): events are
  /// appended to `events` in stream order (consecutive data bytes as one
  /// Data event), answers to the peer's negotiation to `wire`.
  void receive(std::span<const std::uint8_t> bytes, std::vector<Event>& events,
               std::vector<std::uint8_t>& wire);

  /// Data for the peer: binary when our BINARY option is on, NVT otherwise.
  void encodeData(std::span<const std::uint8_t> data, std::vector<std::uint8_t>& wire) const {
    appendData(wire, data, enabled(Side::Local, kBinary));
  }

  [[nodiscard]] const Counters& counters() const { return counters_; }

 private:
  enum class Parse : std::uint8_t { Data, Cr, Iac, Verb, SbOption, SbData, SbIac };
  struct Q {
    OptionState state = OptionState::No;
    bool queuedOpposite = false;
  };

  void onNegotiation(std::uint8_t verb, std::uint8_t option, std::vector<Event>& events,
                     std::vector<std::uint8_t>& wire);
  void onCommand(std::uint8_t command, std::vector<Event>& events);
  void dataByte(std::uint8_t b);
  void flushData(std::vector<Event>& events);
  Q& q(Side side, std::uint8_t option) { return side == Side::Local ? us_[option] : him_[option]; }

  Policy policy_;
  std::array<Q, 256> us_{};
  std::array<Q, 256> him_{};
  Parse parse_ = Parse::Data;
  std::uint8_t verb_ = 0;
  std::uint8_t sbOption_ = 0;
  bool sbOverflow_ = false;
  std::vector<std::uint8_t> sb_;
  std::vector<std::uint8_t> data_;
  Counters counters_;
};

}  // namespace director::link::telnet

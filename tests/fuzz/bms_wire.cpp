// SPDX-License-Identifier: MIT
/// @file
/// @brief The BMS wire decoders, both directions, and the client's protocol checks
///        (bms::ClientSession) fed a hostile server's bytes. The first byte picks the fragmenting.
///        Invariants: a decoded message re-encodes to the very bytes it came from (one layout table
///        both ways); the decoder holds at most one partial message; the client session ends on a
///        violation and never takes records it was not promised.
#include <algorithm>

#include "core/bms/client_session.hpp"
#include "core/bms/wire.hpp"
#include "tests/fuzz/fuzz_target.hpp"

// A namespace per target: the replay test builds them all in one unit.
namespace director::fuzz::bms_wire_target {
using namespace ::director::bms;

namespace {

/// Feeds `stream` in chunks of `chunk`; every message must re-encode to
/// its own bytes, and the decoder must hold at most one message.
template <typename M>
void decodeAll(bytes::ByteSpan stream, std::size_t chunk) {
  Decoder<M> d;
  std::uint64_t offset = 0;
  for (std::size_t pos = 0; pos < stream.size(); pos += chunk) {
    d.feed(stream.subspan(pos, std::min(chunk, stream.size() - pos)));
    M m;
    for (;;) {
      const auto step = d.next(m);
      if (step != Decoder<M>::Step::Message) break;
      const bytes::Bytes again = encode(m);
      DIRECTOR_FUZZ_CHECK(offset + again.size() <= stream.size());
      DIRECTOR_FUZZ_CHECK(std::equal(again.begin(), again.end(), stream.begin() + offset));
      offset += again.size();
    }
    if (d.error()) return;
    DIRECTOR_FUZZ_CHECK(d.buffered() <= kHeaderSize + 0xFFFF + chunk);
  }
}

}  // namespace

DIRECTOR_FUZZ_TARGET(bms_wire) {
  fuzz::Input in(data, size);
  const std::size_t chunk = 1 + in.option() % 48;
  const bytes::ByteSpan stream(in.rest(), in.restSize());
  decodeAll<ClientMessage>(stream, chunk);
  decodeAll<ServerMessage>(stream, chunk);
  (void)decodeClientMessage(stream);
  (void)decodeServerMessage(stream);

  // The client library's view of the same bytes from a server.
  std::uint64_t samples = 0;
  bool ended = false;
  ClientSession::Handlers handlers;
  handlers.sample = [&](const BodySample& s) {
    ++samples;
    DIRECTOR_FUZZ_CHECK(!ended);
    DIRECTOR_FUZZ_CHECK(s.raw.size() == body::fieldCount(s.record.mask));
  };
  handlers.ended = [&](const Status&) {
    DIRECTOR_FUZZ_CHECK(!ended);
    ended = true;
  };
  ClientSession session({body::kMaskAll, 50'000, Mode::Stream}, handlers);
  Instant at{};
  for (std::size_t pos = 0; pos < stream.size(); pos += chunk) {
    at += std::chrono::milliseconds(1);
    session.onBytes(stream.subspan(pos, std::min(chunk, stream.size() - pos)), at);
  }
  DIRECTOR_FUZZ_CHECK(samples == session.stats().records);
  return 0;
}

}  // namespace director::fuzz::bms_wire_target

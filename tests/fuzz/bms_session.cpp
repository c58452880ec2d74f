// SPDX-License-Identifier: MIT
/// @file
/// @brief The server side of one BMS connection (bms::ServerSession) in virtual time, driven by a
///        hostile client: the input is split into steps, each step either client bytes (any
///        fragment, served under a small budget), a model update, a stretch of time, or the
///        transport taking output. Invariants: the queue stays within its bounds however the client
///        behaves; after ERROR nothing more is accepted; everything that leaves is a well-formed
///        server message.
#include <algorithm>

#include "core/bms/frame_source.hpp"
#include "core/bms/session.hpp"
#include "core/bms/values.hpp"
#include "core/scheduler.hpp"
#include "tests/fuzz/fuzz_target.hpp"

// A namespace per target: the replay test builds them all in one unit.
namespace director::fuzz::bms_session_target {
using namespace ::director::bms;

DIRECTOR_FUZZ_TARGET(bms_session) {
  fuzz::Input in(data, size);
  VirtualScheduler scheduler{Instant{std::chrono::seconds(1)}};
  SourceInfo info;
  info.nominalRateHz = 100;
  info.available = static_cast<body::PartMask>((in.option() & body::kMaskAll) | body::kMaskLA);
  FrameHub hub(info);
  SessionLimits limits;
  limits.queueRecords = 1 + in.option() % 8;
  limits.maxRateMilliHz = 200'000;
  limits.helloTimeout = std::chrono::milliseconds(50);
  ServerSession session(scheduler, hub, limits, 7, [] {});
  bool closedSeen = false;
  std::uint64_t sequence = 0;
  ClientSideDecoder out;
  const auto drain = [&](std::size_t n) {
    for (const auto& m : session.takeOutput(scheduler.now(), n)) {
      out.feed(m);
      ServerMessage message;
      DIRECTOR_FUZZ_CHECK(out.next(message) == ClientSideDecoder::Step::Message);
      DIRECTOR_FUZZ_CHECK(out.buffered() == 0);
      if (std::holds_alternative<ErrorMessage>(message)) closedSeen = true;
    }
  };
  while (in.restSize() > 0) {
    const std::uint8_t step = in.option();
    switch (step % 4) {
      case 0: {  // client bytes: the next (step / 4) bytes, served a few messages at a time
        const std::size_t n = std::min<std::size_t>(step / 4, in.restSize());
        const bytes::ByteSpan bytes(in.rest(), n);
        for (std::size_t i = 0; i < n; ++i) in.option();
        const bool wasClosing = session.closing();
        const auto messagesBefore = session.stats().messagesIn;
        session.feed(bytes);
        while (session.serve(1 + step % 3)) {
        }
        if (wasClosing) DIRECTOR_FUZZ_CHECK(session.stats().messagesIn == messagesBefore);
        break;
      }
      case 1: {  // a model update
        body::BodyFrame f = nanFrame();
        f.sequence = ++sequence;
        f.updatedAt = scheduler.now();
        hub.publish(f);
        break;
      }
      case 2:  // time passes (the HELLO timeout, the stream schedule)
        scheduler.runFor(std::chrono::milliseconds(step / 4));
        break;
      default:  // the socket takes some output
        drain(step / 4);
        break;
    }
    DIRECTOR_FUZZ_CHECK(session.queuedRecords() <= limits.queueRecords);
    DIRECTOR_FUZZ_CHECK(session.stats().pollsDropped <= session.stats().messagesIn);
  }
  drain(static_cast<std::size_t>(-1));
  DIRECTOR_FUZZ_CHECK(closedSeen == session.closing());
  return 0;
}

}  // namespace director::fuzz::bms_session_target

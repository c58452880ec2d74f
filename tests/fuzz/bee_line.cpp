// SPDX-License-Identifier: MIT
/// @file
/// @brief The bee's line protocol as the TCP server runs it: the line splitter (the 1 MiB limit, CR
///        LF) and the service answering each line, the bee animating in virtual time (a millisecond
///        per line, one 60 Hz cycle per 17 lines, and a few cycles at the end: enough to run every
///        program the lines start, few enough to keep the target fast). Invariants: every line gets
///        at most one reply, a reply is one line of printable text within its length limit, and a
///        line longer than the limit is refused for good.
#include <algorithm>

#include "core/scheduler.hpp"
#include "core/text.hpp"
#include "server/bee/bee_service.hpp"
#include "tests/fuzz/fuzz_target.hpp"

// A namespace per target: the replay test builds them all in one unit.
namespace director::fuzz::bee_line_target {

DIRECTOR_FUZZ_TARGET(bee_line) {
  fuzz::Input in(data, size);
  const std::size_t chunk = 1 + in.option() % 64;
  const std::size_t maxLine = 16 + in.option() * 4;  // small limits reach TooLong quickly
  VirtualScheduler scheduler{Instant{std::chrono::seconds(1)}};
  beeserver::BeeService service(scheduler);
  service.start(scheduler.now());
  beeserver::ClientState client;
  text::LineSplitter lines(maxLine);
  const std::string_view stream(reinterpret_cast<const char*>(in.rest()), in.restSize());
  bool tooLong = false;
  for (std::size_t pos = 0; pos < stream.size() && !client.closing; pos += chunk) {
    lines.feed(stream.substr(pos, chunk));
    std::string line;
    for (;;) {
      const auto step = lines.next(line);
      if (step == text::LineSplitter::Step::NeedMore) break;
      if (step == text::LineSplitter::Step::TooLong) {
        tooLong = true;
        break;
      }
      DIRECTOR_FUZZ_CHECK(!tooLong);
      DIRECTOR_FUZZ_CHECK(line.size() <= maxLine);
      DIRECTOR_FUZZ_CHECK(line.find('\n') == std::string::npos);
      if (const auto reply = service.handle(line, client)) {
        DIRECTOR_FUZZ_CHECK(reply->size() <= std::string("error ").size() + beeserver::kMaxReason);
        for (const char c : *reply) DIRECTOR_FUZZ_CHECK(static_cast<unsigned char>(c) >= 0x20);
      }
      if (client.closing) break;
      scheduler.runFor(std::chrono::milliseconds(1));
    }
    DIRECTOR_FUZZ_CHECK(lines.buffered() <= maxLine + 1 + chunk);
    if (tooLong) break;
  }
  scheduler.runFor(std::chrono::milliseconds(50));
  service.stop();
  return 0;
}

}  // namespace director::fuzz::bee_line_target

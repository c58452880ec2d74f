// SPDX-License-Identifier: MIT
#include "io/signals.hpp"

#include <csignal>

#include <spdlog/spdlog.h>

namespace director::io {

int runUntilSignal(RealtimeRunner& runner) {
  boost::asio::signal_set signals(runner.context(), SIGINT, SIGTERM);
  signals.async_wait([&runner](const boost::system::error_code& error, int number) {
    if (error) return;
    spdlog::info("{}: stopping", number == SIGINT ? "SIGINT" : "SIGTERM");
    runner.stop();
  });
  runner.run();
  return 0;
}

}  // namespace director::io

// SPDX-License-Identifier: MIT
/// @file
/// @brief StopSignals and runUntilSignal on an Asio signal_set (signals.hpp).
#include "io/signals.hpp"

#include <csignal>

#include <spdlog/spdlog.h>

#include "io/asio.hpp"

namespace director::io {

struct StopSignals::Impl {
  Impl(RealtimeRunner& runner, std::function<void(std::string_view)> f)
      : signals(runner.context(), SIGINT, SIGTERM), stop(std::move(f)) {
    signals.async_wait([this](const boost::system::error_code& error, int number) {
      if (error) return;
      if (stop) stop(number == SIGINT ? "SIGINT" : "SIGTERM");
    });
  }
  boost::asio::signal_set signals;
  std::function<void(std::string_view)> stop;
};

StopSignals::StopSignals(RealtimeRunner& runner, std::function<void(std::string_view)> stop)
    : impl_(std::make_unique<Impl>(runner, std::move(stop))) {}

StopSignals::~StopSignals() = default;

int runUntilSignal(RealtimeRunner& runner) {
  StopSignals signals(runner, [&runner](std::string_view name) {
    spdlog::info("{}: stopping", name);
    runner.stop();
  });
  runner.run();
  return 0;
}

}  // namespace director::io

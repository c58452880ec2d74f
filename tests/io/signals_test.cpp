// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of io/signals.hpp: Stopping when the user says so.
#include "io/signals.hpp"

#include <signal.h>
#include <unistd.h>

#include <gtest/gtest.h>

namespace director::io {
namespace {

TEST(RunUntilSignal, SigtermStopsTheRunnerAndReturnsZero) {
  RealtimeRunner runner;
  int ticks = 0;
  PeriodicTimer timer(runner);
  timer.startHz(runner.now(), 100.0, [&](std::int64_t k, Instant) {
    ++ticks;
    if (k == 2) ::kill(::getpid(), SIGTERM);  // as a user's kill would
  });
  EXPECT_EQ(runUntilSignal(runner), 0);
  EXPECT_GE(ticks, 3);
}

TEST(RunUntilSignal, SigintToo) {
  RealtimeRunner runner;
  runner.post([] { ::kill(::getpid(), SIGINT); });
  EXPECT_EQ(runUntilSignal(runner), 0);
}

}  // namespace
}  // namespace director::io

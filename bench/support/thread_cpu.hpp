// SPDX-License-Identifier: MIT
/// @file
/// @brief The CPU time (user + system) the calling thread has used, for benchmarks that
///        report one thread's share of a core (getrusage RUSAGE_THREAD).
#pragma once

#include <sys/resource.h>

#include <chrono>

#include "core/time.hpp"

namespace director::bench {

/// User + system CPU of the calling thread since it started.
inline Duration threadCpu() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return std::chrono::seconds(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         std::chrono::microseconds(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace director::bench

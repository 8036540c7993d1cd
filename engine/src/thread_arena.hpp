// SPDX-License-Identifier: MIT
#pragma once

// Runs work on a oneTBB arena of a chosen size, so that a thread count given by the user bounds
// every parallel loop inside (0 means all cores).
#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <stdexcept>
#include <utility>

#include "fuzzyq/solver_options.hpp"

namespace fuzzyq::detail {

inline int resolve_threads(int threads) {
  if (threads < 0 || threads > kMaxThreads) {
    throw std::invalid_argument(
        fmt::format("threads = {} is outside 0 to {} (0: all cores)", threads, kMaxThreads));
  }
  return threads == 0 ? tbb::this_task_arena::max_concurrency() : threads;
}

// The threads an arena of `threads` really runs on: oneTBB caps its workers for the whole process
// (global_control's max_allowed_parallelism, by default the cores) whatever size an arena asks
// for, so `--threads 3` on 2 cores runs 2 unless the caller raised the cap.
inline int threads_that_run(int threads) {
  const auto cap = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  return std::min(resolve_threads(threads), static_cast<int>(std::max<std::size_t>(cap, 1)));
}

template <class F>
decltype(auto) run_with_threads(int threads, F&& work) {
  tbb::task_arena arena(resolve_threads(threads));
  return arena.execute(std::forward<F>(work));
}

}  // namespace fuzzyq::detail

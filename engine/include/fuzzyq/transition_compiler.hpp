// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <functional>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/transition_table.hpp"

namespace fuzzyq {

// Progress of a compile: reported about twice a second from a worker thread, one call at a time,
// and once more when every row is done.
struct CompileProgress {
  std::size_t rows_done;
  std::size_t rows_total;
  double seconds;
};

struct CompileOptions {
  int threads = 0;                                          // 0: all cores
  std::function<void(const CompileProgress&)> on_progress;  // optional
};

// Calls the model once for every (center x_i, action u_j), in parallel on oneTBB, and compiles the
// memberships of each next state into a TransitionTable. Throws std::runtime_error naming the state
// and action when the model returns a non-finite next state or reward.
[[nodiscard]] TransitionTable compile_transitions(const Problem& problem,
                                                  const CompileOptions& options = {});

}  // namespace fuzzyq

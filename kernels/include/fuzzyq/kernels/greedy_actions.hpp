// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace fuzzyq::kernels {

// For every state i of an (N x actions) row-major table, the index of its largest entry, the lowest
// index on ties: j*_i = argmax_j theta_ij. These are the exact (crisp) actions at the centers, and
// the ingredients of the paper's interpolated policy (section 6.1). Parallel over states.
void greedy_actions(std::span<const double> theta, std::size_t actions,
                    std::span<std::int32_t> best);

// The plain twin: the test oracle.
void greedy_actions_reference(std::span<const double> theta, std::size_t actions,
                              std::span<std::int32_t> best);

}  // namespace fuzzyq::kernels

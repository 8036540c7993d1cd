// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "fuzzyq/problem.hpp"

namespace fuzzyq {

// A theta_0 for `to` from a solution of `from`: the same model and actions on another partition
// (typically a coarser grid). Entry (i, j) is the interpolated Q-value sum_k mu_k(x_i) theta_kj of
// `from` at the center x_i of `to` (eq. 3), so that a fine solve starts where the coarse one
// ended. Parallel over the centers. std::invalid_argument when the two disagree on dimensions or
// actions, or theta has the wrong size.
[[nodiscard]] std::vector<double> interpolate_theta(const Problem& from,
                                                    std::span<const double> theta,
                                                    const Problem& to);
// The rows [first, first + count) of the same (count x actions): for a distributed solve's rank,
// which starts only its own states.
[[nodiscard]] std::vector<double> interpolate_theta(const Problem& from,
                                                    std::span<const double> theta,
                                                    const Problem& to, std::size_t first,
                                                    std::size_t count);

}  // namespace fuzzyq

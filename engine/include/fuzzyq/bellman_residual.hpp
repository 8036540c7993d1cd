// SPDX-License-Identifier: MIT
#pragma once

// The Bellman residual of an approximate Q-function F(theta) at states that need not be centres:
//   [T F(theta)](x, u_j) - F(theta)(x, u_j),
//   [T Q](x, u) = rho(x, u) + gamma max_j' Q(f(x, u), u_j')   (no future term where f is terminal).
// At the centres of a solved problem it is 0 up to the stop (theta* = T F(theta*) there, eq. 6);
// between them it is what the centres miss, and ||Q* - F(theta)|| <= ||T F(theta) - F(theta)|| /
// (1 - gamma) when taken over every state (T is a gamma-contraction): the estimate with which
// refinement.hpp chooses where to add centres.
#include <span>
#include <vector>

#include "fuzzyq/problem.hpp"

namespace fuzzyq {

// The residual at the centres of `at`'s partition (rows: its states x the actions, row-major), for
// theta solved on `solved`'s; the same model and actions. The model is called once per (point,
// action) as the compiler calls it, with its checks: fuzzyq::InputError naming the state where the
// model is not defined; std::invalid_argument when the problems disagree or theta's size is wrong.
[[nodiscard]] std::vector<double> bellman_residual(const Problem& solved,
                                                   std::span<const double> theta, const Problem& at,
                                                   double gamma, int threads = 0);

}  // namespace fuzzyq

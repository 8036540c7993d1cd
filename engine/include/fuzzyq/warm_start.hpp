// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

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

// A start from a coarser grid of the same problem: `counts` evenly spaced centers in each dimension
// (with_uniform_grid), each at least 2 and at most the problem's. `variant` unset: the coarse grid
// is solved by the fine solve's own variant, under its certificate where that is the parallel
// variant, else the contraction bound (span holds for the parallel variant only). `variant` set
// to parallel: the span certificate, whatever the fine solve's (the coarse theta is only a start,
// and span never needs more sweeps than the contraction bound), to the fine solve's bound or, when
// it stops on delta, to the bound gamma delta / (1 - gamma) its delta amounts to; set to another:
// the contraction bound.
struct CoarseGrid {
  std::vector<std::size_t> counts;
  std::optional<Variant> variant;
};

// The coarse grid's solve, from theta_0 = 0, and what it cost.
struct CoarseStart {
  Problem grid;               // the coarse problem (interpolate_theta's `from`)
  std::vector<double> theta;  // its solution, states x actions
  Variant variant = Variant::parallel;
  Certificate certificate = Certificate::contraction;
  std::size_t rows = 0;
  int iterations = 0;
  double solve_seconds = 0.0;  // its sweeps
  double seconds = 0.0;        // its compile and sweeps
};

// A coarse grid's counts for `problem`, checked before anything is built: one per state dimension,
// each from 2 to the problem's own; std::invalid_argument naming the count and dimension.
void check_coarse_counts(const Problem& problem, const std::vector<std::size_t>& counts);

// Compiles `problem` on coarse.counts with `compile` (its progress callback dropped) and solves it
// with the fine solve's `options` (stop rule, threads, plan; a value order becomes the index order,
// the same from theta_0 = 0; max_iter at least the default's, so that a capped fine solve starts
// where the uncapped one does) by the variant and certificate CoarseGrid describes. `stop` cancels
// the compile (Cancelled) and ends the sweeps early. std::invalid_argument naming the count and
// dimension when a count is below 2, above the problem's, or the list has the wrong length.
[[nodiscard]] CoarseStart solve_coarse_grid(const Problem& problem, const CoarseGrid& coarse,
                                            Variant fine_variant, const SolverOptions& options,
                                            CompileOptions compile = {},
                                            const StopRequest& stop = {});

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
// solve_coarse_grid (fuzzyq/warm_start.hpp): the coarse solve a warm start from a coarser grid
// begins with, shared by the command line's --warm-grid and Python's warm_grid.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

#include "fuzzyq/warm_start.hpp"

namespace fuzzyq {

void check_coarse_counts(const Problem& problem, const std::vector<std::size_t>& counts) {
  if (counts.size() != problem.partition.dims()) {
    throw std::invalid_argument(fmt::format("{} counts for the problem's {} state dimensions",
                                            counts.size(), problem.partition.dims()));
  }
  // A warm start is a coarser solve: one finer than the problem costs more than it saves.
  for (std::size_t k = 0; k < counts.size(); ++k) {
    if (counts[k] > problem.partition.dim(k).size()) {
      throw std::invalid_argument(fmt::format(
          "{} centers in dimension {} are more than the problem's {}: a warm start solves a "
          "coarser grid first",
          counts[k], k, problem.partition.dim(k).size()));
    }
  }
  for (std::size_t k = 0; k < counts.size(); ++k) {
    if (counts[k] < 2) {
      throw std::invalid_argument(
          fmt::format("grid count {} for dimension {} must be at least 2", counts[k], k));
    }
  }
}

CoarseStart solve_coarse_grid(const Problem& problem, const CoarseGrid& coarse,
                              Variant fine_variant, const SolverOptions& options,
                              CompileOptions compile, const StopRequest& stop) {
  const auto began = std::chrono::steady_clock::now();
  const std::vector<std::size_t>& counts = coarse.counts;
  check_coarse_counts(problem, counts);
  CoarseStart out{with_uniform_grid(problem, counts), {}};
  out.variant = coarse.variant.value_or(fine_variant);
  compile.on_progress = {};
  if (stop) compile.stop_requested = stop;
  const CompiledModel table = compile_model(out.grid, compile);
  SolverOptions o = options;
  // The fine solve's cap, or the default where that is higher: a fine solve capped to be resumed
  // later (--max-iter with --checkpoint) starts where the uncapped one does, so that its resume
  // ends bitwise where the uncapped solve ends.
  o.max_iter = std::max(options.max_iter, SolverOptions{}.max_iter);
  // From theta_0 = 0 the value order is the index order: the same sweeps, without the warning
  // that a value order from 0 gives.
  if (o.serial_order == SerialOrder::value) o.serial_order = SerialOrder::c;
  if (coarse.variant == Variant::parallel) {
    o.certificate = Certificate::span;
    // A fine solve that stops on delta gives the span certificate the bound its delta amounts to
    // under the contraction bound: the coarse theta is only a start, and it is as close as the
    // fine solve's own stop asks.
    if (!(o.bound > 0.0)) o.bound = o.gamma * o.delta / (1.0 - o.gamma);
  } else if (out.variant != Variant::parallel) {
    o.certificate = Certificate::contraction;
  }
  SolveResult r = solve(table, out.variant, o, {}, SolveStart{}, stop);
  out.theta = std::move(r.theta);
  out.certificate = o.certificate;
  out.rows = table.rows();
  out.iterations = r.iterations;
  out.solve_seconds = r.seconds;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  return out;
}

}  // namespace fuzzyq

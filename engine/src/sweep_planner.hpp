// SPDX-License-Identifier: MIT
#pragma once

// The planner's decisions for a Jacobi solve over a stencil table (fuzzyq/sweep_plan.hpp): the
// estimate's rule, whether a solve is long enough to measure, and the schedule of the timed
// trials. It knows nothing of tables or kernels: the solver runs the sweeps and reports their
// times.

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "fuzzyq/sweep_plan.hpp"

namespace fuzzyq::detail {

inline constexpr int kRows = 0;
inline constexpr int kCells = 1;

// The estimate: cells where a row has at least 16 corner x action terms, and only when the cell
// sweep has real 8-lane vectors (AVX-512). Below 16 terms a group's fixed work is spread over too
// little arithmetic; without AVX-512 the emulated lanes and scalar scatters made the cell order
// 1.8 to 8 times slower than the row order on an AMD Zen 3 (docs/DESIGN.md, the sweep plan).
[[nodiscard]] inline int estimated_body(std::size_t terms, bool wide_cells) noexcept {
  return wide_cells && terms >= 16 ? kCells : kRows;
}

// Sweeps left before the stop rule, estimated from the first sweep's delta: Jacobi sweeps contract
// by gamma at least, so delta_k <= gamma^(k-1) delta_1. Capped by the sweeps max_iter leaves.
[[nodiscard]] inline int estimated_sweeps_left(double first_delta, double target_delta,
                                               double gamma, int left) noexcept {
  if (!(first_delta > target_delta)) return 0;
  if (!(gamma > 0.0)) return std::min(left, 1);
  const double k = std::ceil(std::log(target_delta / first_delta) / std::log(gamma));
  return k >= static_cast<double>(left) ? left : static_cast<int>(k);
}

// The automatic plan measures when enough sweeps are left after the first for the trials to cost
// at most 3% of the solve. Trying the row order costs at most one slower sweep (its layout is a
// copy of theta); trying the cell order first builds its table, measured at about 10 sweeps of
// the 41 x 41 x 21 x 21 grid (0.6 s against 62 to 80 ms per sweep, AMD EPYC with AVX-512).
inline constexpr int kMeasureRowsFromSweeps = 100;
inline constexpr int kMeasureCellsFromSweeps = 400;

// The timed trials between the estimate's body and the other one. Sweep 1 of the solve has run
// with the estimate (untimed: it touches the buffers first). Then the estimate, the other, and,
// unless the other was clearly slower (by over 25%), both once more; the body with the lower
// best time wins. Every trial sweep is a real iteration of the solve.
class PlanTrials {
 public:
  explicit PlanTrials(int first) : order_{first, 1 - first, first, 1 - first} {}

  // The body of the next trial sweep, or nullopt once decided.
  [[nodiscard]] std::optional<int> next() const {
    if (decided_) return std::nullopt;
    return order_[done_];
  }

  void record(double seconds) {
    const int body = order_[done_];
    best_[body] = std::min(best_[body], seconds);
    times_[body].push_back(seconds);
    ++done_;
    const bool clear = done_ == 2 && best_[order_[1]] > 1.25 * best_[order_[0]];
    if (clear || done_ == 4) decided_ = true;
  }

  [[nodiscard]] bool decided() const noexcept { return decided_; }
  [[nodiscard]] int winner() const noexcept {
    return best_[kCells] < best_[kRows] ? kCells : kRows;
  }
  [[nodiscard]] std::vector<PlanTiming> timings() const {
    std::vector<PlanTiming> out;
    for (int body : {kRows, kCells}) {
      if (!times_[body].empty()) out.push_back({body == kCells ? "cells" : "rows", times_[body]});
    }
    return out;
  }

 private:
  int order_[4];
  int done_ = 0;
  bool decided_ = false;
  double best_[2] = {std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::infinity()};
  std::vector<double> times_[2];
};

}  // namespace fuzzyq::detail

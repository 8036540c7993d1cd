// SPDX-License-Identifier: MIT
#pragma once

// The planner's decisions for a Jacobi solve over a stencil table (fuzzyq/sweep_plan.hpp): the
// estimate's rule, whether a solve is long enough to measure, and the schedule of the timed
// trials. It knows nothing of tables or kernels: the solver runs the sweeps and reports their
// times.

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/solver_options.hpp"
#include "fuzzyq/sweep_plan.hpp"

namespace fuzzyq::detail {

// The candidate bodies of a Jacobi sweep over a stencil table: the sweep orders other than auto,
// named in their table (fuzzyq/solver_options.hpp's kSweepOrders).
using Body = SweepOrder;
inline constexpr Body kRows = SweepOrder::rows;      // row order, theta row-major
inline constexpr Body kSplit9 = SweepOrder::split9;  // row order, theta split9 (9 actions, 3-8 D)
inline constexpr Body kCells = SweepOrder::cells;    // the cell-major form

[[nodiscard]] inline std::string_view body_name(Body body) noexcept { return to_string(body); }

// The estimate, from the table's corners and actions per row (terms = corners x actions):
//  - rows for 2 to 5 actions (kernels::kGroupedRowsMaxActions), whose Jacobi rows run in groups
//    of 4 or 8 side by side (kernels/src/stencil_row_group.hpp), except that with 8-lane vectors
//    the cells take 3 to 5 actions from 64 terms a row: on the shape benchmark's random tables
//    the grouped rows beat the cell order on every shape of 2 and 3 actions, and of 5 on the avx2
//    copy and in 2-D, and lost to it with 8 lanes at 5 actions from 4-D; on the smooth maps of
//    bench/plan_estimate.py the cells won with 8 lanes at 6-D and 3 actions as well
//    (docs/PERFORMANCE.md);
//  - with 8-lane vectors (the kernels' AVX-512 copy), cells where a row has at least 16 terms,
//    else split9 where the table allows it, else rows. Below 16 terms a group's fixed work is
//    spread over too little arithmetic.
//  - without them (the avx2 and baseline copies), split9 where the table allows it; else cells
//    where a row has 64 corners or more (6-D) or at least 240 terms, else rows. The cell order
//    keeps its 8 rows in two 4-lane halves there and wins only where the row bodies' per-row work
//    is largest: the avx2 copy on the Zen 5 (random tables, 2 threads, ns/row, rows against cells)
//    ran d = 6 at 140 / 57 (M = 15) and 154 / 74 (M = 25) and d = 4, M = 15 at 29 / 23, but
//    d = 2, M = 25 at 17 / 25 (docs/PERFORMANCE.md).
// The cell order's table costs about 6 sweeps to build (below); the cell sweep has measured up to
// 3x the rows body's speed but often only 1.1x to 1.3x split9's (the 41 grid: 0.045 s against
// 0.050 and 0.13): it cannot be counted on to pay for itself in fewer than about 20 sweeps, so a
// solve capped below that never estimates it.
inline constexpr int kCellsFromMaxIter = 20;

// Whether a Jacobi solve with these options may sweep in the cell order at all: asked for, or under
// the automatic plan when every order is measured or the solve may be long enough for the cells
// to pay (the estimate, the trials and a kept measurement all hold to it). The memory estimate
// reads it to count the cell form.
[[nodiscard]] inline bool may_sweep_cells(SweepOrder order, PlanMode plan, int max_iter) noexcept {
  if (order != SweepOrder::automatic) return order == SweepOrder::cells;
  return plan == PlanMode::measure || max_iter >= kCellsFromMaxIter;
}

[[nodiscard]] inline Body estimated_body(std::size_t corners, std::size_t actions, bool wide_cells,
                                         bool split9_fits,
                                         int max_iter = kCellsFromMaxIter) noexcept {
  const bool cells_pay = max_iter >= kCellsFromMaxIter;
  const std::size_t terms = corners * actions;
  if (actions <= kernels::kGroupedRowsMaxActions) {
    return wide_cells && cells_pay && actions >= 3 && terms >= 64 ? kCells : kRows;
  }
  if (wide_cells) {
    if (cells_pay && terms >= 16) return kCells;
    return split9_fits ? kSplit9 : kRows;
  }
  if (split9_fits) return kSplit9;
  return cells_pay && (corners >= 64 || terms >= 240) ? kCells : kRows;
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
// at most 3% of the solve. Trying a row order costs at most one slower sweep (its layout is a copy
// of theta); trying the cell order first builds its table, measured at about 6 sweeps of the
// 41 x 41 x 21 x 21 grid (0.30 s against 46 to 67 ms per sweep, AMD EPYC with AVX-512).
inline constexpr int kMeasureRowsFromSweeps = 100;
inline constexpr int kMeasureCellsFromSweeps = 400;

// The timed trials among the candidates, the estimate's first. Sweep 1 of the solve has run with
// the estimate (untimed: it touches the buffers first). Then each candidate once, and those within
// 25% of the best once more; the lowest best time wins. Every trial sweep is a real iteration.
class PlanTrials {
 public:
  PlanTrials(Body first, const std::vector<Body>& others) {
    order_.push_back(first);
    for (Body b : others) {
      if (b != first) order_.push_back(b);
    }
    round_ = order_.size();
  }

  // The body of the next trial sweep, or nullopt once decided.
  [[nodiscard]] std::optional<Body> next() const {
    if (decided()) return std::nullopt;
    return order_[done_];
  }

  void record(double seconds) {
    const std::size_t body = slot(order_[done_]);
    best_[body] = std::min(best_[body], seconds);
    times_[body].push_back(seconds);
    if (++done_ == round_) {
      // The second round: the close ones again.
      const double best = best_[slot(winner())];
      for (std::size_t k = 0; k < round_; ++k) {
        if (best_[slot(order_[k])] <= 1.25 * best) order_.push_back(order_[k]);
      }
      if (order_.size() == round_ + 1) order_.pop_back();  // the winner alone: decided
    }
  }

  [[nodiscard]] bool decided() const noexcept { return done_ >= round_ && done_ == order_.size(); }
  // The lowest best time; a tie goes to the first candidate (the estimate's).
  [[nodiscard]] Body winner() const noexcept {
    Body w = order_[0];
    for (const auto& b : kSweepOrders) {
      if (best_[slot(b.value)] < best_[slot(w)]) w = b.value;
    }
    return w;
  }
  [[nodiscard]] std::vector<PlanTiming> timings() const {
    std::vector<PlanTiming> out;
    for (const auto& b : kSweepOrders) {
      if (!times_[slot(b.value)].empty())
        out.push_back({std::string(b.name), times_[slot(b.value)]});
    }
    return out;
  }

 private:
  static constexpr std::size_t kSlots = kSweepOrders.size();
  static constexpr std::size_t slot(Body b) noexcept { return static_cast<std::size_t>(b); }

  std::vector<Body> order_;
  std::size_t round_ = 0;
  std::size_t done_ = 0;
  std::array<double, kSlots> best_ = filled(std::numeric_limits<double>::infinity());
  std::array<std::vector<double>, kSlots> times_;

  static constexpr std::array<double, kSlots> filled(double v) noexcept {
    std::array<double, kSlots> a{};
    for (double& x : a) x = v;
    return a;
  }
};

}  // namespace fuzzyq::detail

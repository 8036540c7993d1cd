// SPDX-License-Identifier: MIT
#pragma once

// The iterate of a solve as its sweeps hold it: 64-byte aligned buffers in the running body's
// theta layout (split9 for the split9 body, and for the Gauss-Seidel variants over a stencil with
// 9 actions; row-major otherwise), the cell form when the cell body runs, and the serial sweep's
// slices that let a stop interrupt it. theta_0 = 0 (Algorithms 1 and 2, line 1) is the same in
// every layout; the result is converted to row-major at the end.

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <optional>
#include <span>
#include <type_traits>
#include <vector>

#include "aligned_buffer.hpp"
#include "fuzzyq/kernels/cell_table.hpp"
#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"
#include "fuzzyq/log.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/stencil_table.hpp"
#include "fuzzyq/stochastic_table.hpp"
#include "sweep_planner.hpp"

namespace fuzzyq::detail {

template <class Table>
class SweepBuffers {
 public:
  static constexpr bool kStencil = std::is_same_v<Table, StencilTable>;
  // The tables whose Jacobi sweep has several bodies (a stochastic table's sweeps its nodes').
  static constexpr bool kBodies = kStencil || std::is_same_v<Table, StochasticTable>;
  using Cells = std::conditional_t<kStencil, kernels::CellTable, kernels::ExpectedCellTable>;
  using Clock = std::chrono::steady_clock;

  // `choice`: the Jacobi variants over a stencil (or stochastic) table, whose layout follows
  // their body; the others keep the table's preferred layout. `double_buffered`: a Jacobi or block
  // sweep, which writes into a spare copy.
  SweepBuffers(const Table& table, bool choice, bool double_buffered,
               std::span<const double> theta0, Body body, Variant variant)
      : table_(table),
        choice_(choice),
        variant_(variant),
        theta_(table.rows()),
        spare_(double_buffered ? table.rows() : 0) {
    layout_ = layout_of(body);
    if (!theta0.empty()) kernels::to_theta_layout(layout_, table.actions(), theta0, theta_.span());
  }

  [[nodiscard]] std::span<double> theta() { return theta_.span(); }
  [[nodiscard]] std::span<double> spare() { return spare_.span(); }
  [[nodiscard]] kernels::ThetaLayout layout() const noexcept { return layout_; }
  [[nodiscard]] const Cells& cells() const noexcept { return cells_; }
  void swap() { theta_.swap(spare_); }

  // Makes body b the one that sweeps: its cell form built, theta moved into its layout.
  void use_body(Body b) {
    if constexpr (kBodies) {
      const std::size_t m = table_.actions();
      if (b == kCells && cells_.groups() == 0 && table_.rows() > 0) {
        const auto built = Clock::now();
        cells_ = kernels::build_cell_table(table_.view(), m);
        logger()->debug(
            "{}: {} rows in {} cell groups ({:.2f} rows per group, {:.1f} MiB) in {:.3f} s",
            to_string(variant_), table_.rows(), cells_.groups(), cells_.rows_per_group(),
            static_cast<double>(cells_.bytes()) / (1024.0 * 1024.0),
            std::chrono::duration<double>(Clock::now() - built).count());
      }
      const kernels::ThetaLayout to = layout_of(b);
      if (to != layout_) {
        if (to == kernels::ThetaLayout::row_major) {
          kernels::from_theta_layout(layout_, m, theta_.span(), spare_.span());
        } else {
          kernels::to_theta_layout(to, m, theta_.span(), spare_.span());
        }
        theta_.swap(spare_);
        layout_ = to;
      }
    }
  }
  // The cell form's memory back, once a plan has chosen another body.
  void drop_cells() { cells_ = {}; }

  // The iterate in row-major order, for observers (checkpoints) and the result.
  [[nodiscard]] std::vector<double> row_major() {
    std::vector<double> out(table_.rows());
    kernels::from_theta_layout(layout_, table_.actions(), theta_.span(), out);
    return out;
  }
  void write_row_major(std::vector<double>& out) {
    kernels::from_theta_layout(layout_, table_.actions(), theta_.span(), out);
  }

 private:
  kernels::ThetaLayout layout_of(Body b) const {
    if constexpr (kStencil) {
      if (!choice_) return kernels::preferred_theta_layout(table_.view(), table_.actions());
    }
    // The split9 body, and a stochastic table's Jacobi sweep of split9 node tables (setup_sweeps).
    if constexpr (kStencil || std::is_same_v<Table, StochasticTable>) {
      if (b == kSplit9) return kernels::ThetaLayout::split9;
    }
    return kernels::ThetaLayout::row_major;
  }

  const Table& table_;
  bool choice_;
  Variant variant_;
  AlignedBuffer theta_, spare_;
  kernels::ThetaLayout layout_ = kernels::ThetaLayout::row_major;
  Cells cells_;
};

// A serial sweep that a stop request can interrupt. It updates theta in place, so a sweep that may
// take longer than kWholeSweepSeconds keeps a copy of its start and runs in slices of its visit
// order of about 20 ms, asking between slices; a stop puts the copy back. A slice runs in a
// cancellable group (SweepCanceller), so that a slice longer than planned (one state of 100,000
// actions is seconds) ends within a row of the stop too. A shorter sweep runs whole: the copy
// would cost about 4% of a sweep, for a wait below 0.1 s.
class SlicedSweeps {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr double kWholeSweepSeconds = 0.1;
  static constexpr double kSliceSeconds = 0.02;

  SlicedSweeps(const StopRequest& stop, std::size_t states, std::size_t actions,
               const kernels::VisitOrder& order)
      : stop_(stop), order_(order), length_(std::max<std::size_t>(1, 4096 / actions)) {
    if (stop_) before_ = AlignedBuffer(states * actions);
    if (stop_ && order.states.empty()) {
      every_state_.resize(states);
      std::iota(every_state_.begin(), every_state_.end(), 0);
    }
  }

  // One sweep of `sweep_part(part, cancellable)` (a sweep over a part of the visit order,
  // returning its change, or nullopt when it was cancellable and cancelled) over theta; nullopt
  // when a stop came (theta is then the sweep's start again).
  template <class SweepPart>
  std::optional<double> run(std::span<double> theta, const SweepPart& sweep_part) {
    const auto began = Clock::now();
    const auto timed = [&](double change) {
      last_sweep_ = std::chrono::duration<double>(Clock::now() - began).count();
      return change;
    };
    if (!stop_ || last_sweep_ < kWholeSweepSeconds) return timed(*sweep_part(order_, false));
    std::copy(theta.begin(), theta.end(), before_.span().begin());
    const std::span<const std::int32_t> states =
        order_.states.empty() ? std::span<const std::int32_t>(every_state_) : order_.states;
    std::size_t at = 0;
    double change = 0.0;
    while (at < states.size()) {
      if (stop_()) {
        std::copy(before_.span().begin(), before_.span().end(), theta.begin());
        return std::nullopt;
      }
      const std::size_t n = std::min(length_, states.size() - at);
      const auto slice_began = Clock::now();
      const std::optional<double> part =
          sweep_part(kernels::VisitOrder{states.subspan(at, n), order_.actions}, true);
      if (!part) {
        std::copy(before_.span().begin(), before_.span().end(), theta.begin());
        return std::nullopt;
      }
      change = std::max(change, *part);
      const double took = std::chrono::duration<double>(Clock::now() - slice_began).count();
      at += n;
      const double scale = took > 0.0 ? std::clamp(kSliceSeconds / took, 0.5, 2.0) : 2.0;
      length_ = std::max<std::size_t>(1, static_cast<std::size_t>(static_cast<double>(n) * scale));
    }
    return timed(change);
  }

 private:
  const StopRequest& stop_;
  kernels::VisitOrder order_;
  AlignedBuffer before_{0};
  std::vector<std::int32_t> every_state_;
  std::size_t length_;                      // states per slice, kept across sweeps
  double last_sweep_ = kWholeSweepSeconds;  // the first is sliced
};

}  // namespace fuzzyq::detail

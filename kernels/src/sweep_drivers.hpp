// SPDX-License-Identifier: MIT
#pragma once

// The two ways of running a row body over a table: Jacobi (parallel blocks, reading theta, writing
// theta_next) and Gauss-Seidel (all rows in order, in place), and the block Gauss-Seidel sweep
// between them. `row(src, r, scratch)` returns the new value of row r reading theta from src
// (row_backup.hpp). The split9 forms below visit states instead of rows.

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "parallel_blocks.hpp"
#include "row_backup.hpp"
#include "stencil_split9.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail {

// A task of a sweep (a block of block Gauss-Seidel, a block of Jacobi rows) may run for seconds,
// which a cancelled task group would otherwise wait for: it asks every so often whether the group
// that runs it (the engine's SweepCanceller) was cancelled, and if so stops, its half-written
// output being thrown away by the caller. Every kCancelCheckRows rows of the paper's 9 actions;
// for more actions proportionally fewer rows, so that a stop waits about as long whatever the
// count (a row of 100,000 actions is a check of its own).
constexpr std::size_t kCancelCheckRows = 4096;
inline bool cancelled_at(std::size_t row) {
  return row % kCancelCheckRows == 0 && task_group_cancelling();
}
class CancelCheck {
 public:
  explicit CancelCheck(std::size_t actions)
      : period_(std::max<std::size_t>(1, kCancelCheckRows * 9 / std::max<std::size_t>(1, actions))),
        left_(period_) {}
  // Counts one row; true once the group is cancelled (asked at every period-th row).
  bool cancelled() {
    if (--left_ != 0) return false;
    left_ = period_;
    return task_group_cancelling();
  }

 private:
  std::size_t period_;
  std::size_t left_;
};

template <class Row>
double jacobi_rows(std::size_t begin, std::size_t end, std::size_t actions,
                   std::span<const double> theta, std::span<double> theta_next, const Row& row) {
  // 4096 rows per block: large enough that scheduling is noise, small enough to balance two cores
  // on the paper's 6561-row table. The max reduction is exact, so the order in which blocks combine
  // does not change the result: any thread count gives the same bits.
  constexpr std::size_t kGrain = 4096;
  return parallel_block_max(begin, end, kGrain, [&](std::size_t b, std::size_t e) {
    ActionScratch acc(actions);
    CancelCheck check(actions);
    double change = 0.0;
    for (std::size_t r = b; r != e; ++r) {
      if (check.cancelled()) return change;
      const double value = row(OneTheta{theta.data()}, r, acc.data());
      change = std::max(change, abs_diff(value, theta[r]));
      theta_next[r] = value;
    }
    return change;
  });
}

// jacobi_rows through a body of groups of rows (stencil_row_group.hpp): body.group(src, r, out)
// gives rows r .. r + kRows - 1 where body.plain(r), `row` the others and a block's last rows.
template <class Body, class Row>
double jacobi_row_groups(std::size_t begin, std::size_t end, std::size_t actions,
                         std::span<const double> theta, std::span<double> theta_next,
                         const Body& body, const Row& row) {
  constexpr std::size_t kGrain = 4096;  // as jacobi_rows
  constexpr std::size_t kRows = Body::kRows;
  return parallel_block_max(begin, end, kGrain, [&](std::size_t b, std::size_t e) {
    ActionScratch acc(actions);
    CancelCheck check(actions * kRows);  // asked once a group
    const OneTheta src{theta.data()};
    double change = 0.0;
    std::size_t r = b;
    for (; e - r >= kRows; r += kRows) {
      if (check.cancelled()) return change;
      double value[kRows];
      if (body.plain(r)) {
        body.group(src, r, value);
      } else {
        for (std::size_t g = 0; g < kRows; ++g) value[g] = row(src, r + g, acc.data());
      }
      for (std::size_t g = 0; g < kRows; ++g) {
        change = std::max(change, abs_diff(value[g], theta[r + g]));
        theta_next[r + g] = value[g];
      }
    }
    for (; r != e; ++r) {
      const double value = row(src, r, acc.data());
      change = std::max(change, abs_diff(value, theta[r]));
      theta_next[r] = value;
    }
    return change;
  });
}

template <class Row>
double gauss_seidel_rows(std::size_t rows, std::size_t actions, std::span<double> theta,
                         const Row& row, const VisitOrder& order) {
  ActionScratch acc(actions);
  // A sweep run in a cancellable group (the engine's slices of a serial sweep) ends early once it
  // is cancelled: the engine then puts back the theta the sweep started from.
  CancelCheck check(actions);
  double change = 0.0;
  const auto update = [&](std::size_t r) {
    const double value = row(OneTheta{theta.data()}, r, acc.data());
    change = std::max(change, abs_diff(value, theta[r]));
    theta[r] = value;
  };
  if (order.states.empty() && order.actions.empty()) {
    for (std::size_t r = 0; r < rows; ++r) {
      if (check.cancelled()) return change;
      update(r);
    }
    return change;
  }
  const std::size_t states = order.states.empty() ? rows / actions : order.states.size();
  for (std::size_t s = 0; s < states; ++s) {
    const std::size_t i = order.states.empty() ? s : static_cast<std::size_t>(order.states[s]);
    for (std::size_t a = 0; a < actions; ++a) {
      if (check.cancelled()) return change;
      update(i * actions +
             (order.actions.empty() ? a : static_cast<std::size_t>(order.actions[a])));
    }
  }
  return change;
}

// Block Gauss-Seidel: the states in `blocks` contiguous blocks of nearly equal size, each swept in
// place in index order (or in `order`'s, gauss_seidel_sweep.hpp) by one task, reading its own
// states from `current` (as they are updated) and every other state from `previous`. A block's
// values depend only on `previous` and on itself, so the result is the same whatever thread runs
// which block, and whatever runs first.
template <class Row>
double block_gauss_seidel_rows(std::size_t states, std::size_t actions, std::size_t blocks,
                               std::span<const double> previous, std::span<double> current,
                               const Row& row, BlockOrder order) {
  std::vector<double> change(blocks, 0.0);
  parallel_each_index(blocks, [&](std::size_t b) {
    const std::size_t lo = b * states / blocks, hi = (b + 1) * states / blocks;
    std::copy(previous.begin() + static_cast<std::ptrdiff_t>(lo * actions),
              previous.begin() + static_cast<std::ptrdiff_t>(hi * actions),
              current.begin() + static_cast<std::ptrdiff_t>(lo * actions));
    const BlockTheta src{previous.data(), current.data(), lo, hi};
    ActionScratch acc(actions);
    CancelCheck check(actions);
    double c = 0.0;
    for (std::size_t k = lo; k != hi; ++k) {
      const std::size_t i = order.empty() ? k : static_cast<std::size_t>(order[k]);
      for (std::size_t r = i * actions; r != (i + 1) * actions; ++r) {
        if (check.cancelled()) return;
        const double value = row(src, r, acc.data());
        c = std::max(c, abs_diff(value, previous[r]));
        current[r] = value;
      }
    }
    change[b] = c;
  });
  return *std::max_element(change.begin(), change.end());
}

// Jacobi over blocks of the states [first, end): block(begin, end) computes the rows of states
// [begin, end) and returns their largest change. The split9 Jacobi body works a state at a time
// (all its rows together, stencil_split9.hpp).
template <class Block>
double jacobi_state_blocks(std::size_t first, std::size_t end, const Block& block) {
  constexpr std::size_t kGrain = 512;  // states, 4608 rows: as the row-major driver's 4096
  return parallel_block_max(first, end, kGrain, block);
}

// Gauss-Seidel over the split9 layout: rows visited state by state, action by action, so that the
// split position of row (i, j) is computed without a division: 8 i + j for j < 8, 8 N + i for
// j = 8. `row(src, r)` returns the new value of row r = 9 i + j.
template <class Row>
double gauss_seidel_states9(std::size_t states, std::span<double> theta, const Row& row,
                            const VisitOrder& order) {
  CancelCheck check(9);  // as gauss_seidel_rows
  double change = 0.0;
  const std::size_t visits = order.states.empty() ? states : order.states.size();
  for (std::size_t s = 0; s < visits; ++s) {
    const std::size_t i = order.states.empty() ? s : static_cast<std::size_t>(order.states[s]);
    if (check.cancelled()) return change;
    for (std::size_t a = 0; a < 9; ++a) {
      const std::size_t j = order.actions.empty() ? a : static_cast<std::size_t>(order.actions[a]);
      const double value = row(Split9One{theta.data(), states}, 9 * i + j);
      const std::size_t at = j < 8 ? 8 * i + j : 8 * states + i;
      change = std::max(change, abs_diff(value, theta[at]));
      theta[at] = value;
    }
  }
  return change;
}

// Block Gauss-Seidel over the split9 layout: as block_gauss_seidel_rows, state by state. Block b's
// copy of the previous iterate is its lines [8 lo, 8 hi) and its action-8 values [8 N + lo,
// 8 N + hi).
template <class Row>
double block_gauss_seidel_states9(std::size_t states, std::size_t blocks,
                                  std::span<const double> previous, std::span<double> current,
                                  const Row& row, BlockOrder order) {
  std::vector<double> change(blocks, 0.0);
  parallel_each_index(blocks, [&](std::size_t b) {
    const std::size_t lo = b * states / blocks, hi = (b + 1) * states / blocks;
    const auto copy = [&](std::size_t from, std::size_t to) {
      std::copy(previous.begin() + static_cast<std::ptrdiff_t>(from),
                previous.begin() + static_cast<std::ptrdiff_t>(to),
                current.begin() + static_cast<std::ptrdiff_t>(from));
    };
    copy(8 * lo, 8 * hi);
    copy(8 * states + lo, 8 * states + hi);
    const Split9Block src{previous.data(), current.data(), states, lo, hi};
    // A row whose corners all lie in the block reads them from `current` alone, without asking of
    // each corner which buffer holds it: all but the rows near the block's edges.
    const Split9One inside{current.data(), states};
    double c = 0.0;
    for (std::size_t k = lo; k != hi; ++k) {
      if (cancelled_at(8 * k)) return;  // every 512 states
      const std::size_t i = order.empty() ? k : static_cast<std::size_t>(order[k]);
      for (std::size_t j = 0; j < 9; ++j) {
        const std::size_t r = 9 * i + j;
        const double value = row.corners_within(r, lo, hi) ? row(inside, r) : row(src, r);
        const std::size_t at = j < 8 ? 8 * i + j : 8 * states + i;
        c = std::max(c, abs_diff(value, previous[at]));
        current[at] = value;
      }
    }
    change[b] = c;
  });
  return *std::max_element(change.begin(), change.end());
}

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail

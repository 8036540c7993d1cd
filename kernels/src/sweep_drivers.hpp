// SPDX-License-Identifier: MIT
#pragma once

// The two ways of running a row body over a table: Jacobi (parallel blocks, reading theta, writing
// theta_next) and Gauss-Seidel (all rows in order, in place). `row(theta, r, scratch)` returns the
// new value of row r. The split9 forms below visit states instead of rows.

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <algorithm>
#include <cstddef>
#include <span>

#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "row_backup.hpp"

namespace fuzzyq::kernels::detail {

template <class Row>
double jacobi_rows(std::size_t rows, std::size_t actions, std::span<const double> theta,
                   std::span<double> theta_next, const Row& row) {
  // 4096 rows per block: large enough that scheduling is noise, small enough to balance two cores
  // on the paper's 6561-row table. The max reduction is exact, so the order in which blocks combine
  // does not change the result: any thread count gives the same bits.
  constexpr std::size_t kGrain = 4096;
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, rows, kGrain), 0.0,
      [&](const tbb::blocked_range<std::size_t>& range, double change) {
        ActionScratch acc(actions);
        for (std::size_t r = range.begin(); r != range.end(); ++r) {
          const double value = row(theta.data(), r, acc.data());
          change = std::max(change, abs_diff(value, theta[r]));
          theta_next[r] = value;
        }
        return change;
      },
      [](double a, double b) { return std::max(a, b); });
}

template <class Row>
double gauss_seidel_rows(std::size_t rows, std::size_t actions, std::span<double> theta,
                         const Row& row, const VisitOrder& order) {
  ActionScratch acc(actions);
  double change = 0.0;
  const auto update = [&](std::size_t r) {
    const double value = row(theta.data(), r, acc.data());
    change = std::max(change, abs_diff(value, theta[r]));
    theta[r] = value;
  };
  if (order.states.empty() && order.actions.empty()) {
    for (std::size_t r = 0; r < rows; ++r) update(r);
    return change;
  }
  const std::size_t states = rows / actions;
  for (std::size_t s = 0; s < states; ++s) {
    const std::size_t i = order.states.empty() ? s : static_cast<std::size_t>(order.states[s]);
    for (std::size_t a = 0; a < actions; ++a) {
      update(i * actions +
             (order.actions.empty() ? a : static_cast<std::size_t>(order.actions[a])));
    }
  }
  return change;
}

// Jacobi over blocks of states: block(begin, end) computes the rows of states [begin, end) and
// returns their largest change. The split9 Jacobi body works a state at a time (all its rows
// together, stencil_split9.hpp).
template <class Block>
double jacobi_state_blocks(std::size_t states, const Block& block) {
  constexpr std::size_t kGrain = 512;  // states, 4608 rows: as the row-major driver's 4096
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, states, kGrain), 0.0,
      [&](const tbb::blocked_range<std::size_t>& range, double change) {
        return std::max(change, block(range.begin(), range.end()));
      },
      [](double a, double b) { return std::max(a, b); });
}

// Gauss-Seidel over the split9 layout: rows visited state by state, action by action, so that the
// split position of row (i, j) is computed without a division: 8 i + j for j < 8, 8 N + i for
// j = 8. `row(theta, r)` returns the new value of row r = 9 i + j.
template <class Row>
double gauss_seidel_states9(std::size_t states, std::span<double> theta, const Row& row,
                            const VisitOrder& order) {
  double change = 0.0;
  for (std::size_t s = 0; s < states; ++s) {
    const std::size_t i = order.states.empty() ? s : static_cast<std::size_t>(order.states[s]);
    for (std::size_t a = 0; a < 9; ++a) {
      const std::size_t j = order.actions.empty() ? a : static_cast<std::size_t>(order.actions[a]);
      const double value = row(theta.data(), 9 * i + j);
      const std::size_t at = j < 8 ? 8 * i + j : 8 * states + i;
      change = std::max(change, abs_diff(value, theta[at]));
      theta[at] = value;
    }
  }
  return change;
}

}  // namespace fuzzyq::kernels::detail

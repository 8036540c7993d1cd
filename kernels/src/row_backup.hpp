// SPDX-License-Identifier: MIT
#pragma once

// The one row body that both sweeps share (the oneTBB serial/parallel pattern): the Jacobi sweep
// runs it over blocks of rows on many threads, the Gauss-Seidel sweep over all rows in order.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzzyq/kernels/csr_view.hpp"

namespace fuzzyq::kernels::detail {

// Scratch for the per-action sums of one row; on the stack for the usual small action sets.
class ActionScratch {
 public:
  explicit ActionScratch(std::size_t actions)
      : heap_(actions > kStack ? actions : 0), data_(actions > kStack ? heap_.data() : stack_) {}
  double* data() noexcept { return data_; }

 private:
  static constexpr std::size_t kStack = 64;
  double stack_[kStack];
  std::vector<double> heap_;
  double* data_;
};

// reward[r] + gamma * max_j' sum_k w_k theta[col_k * actions + j'] for row r. The sums run over the
// entries in stored order, the max over actions in index order: the reference twins add in the
// same order, which is what makes the comparison bitwise.
inline double row_backup(const CsrView& t, std::size_t actions, double gamma, const double* theta,
                         std::size_t r, double* acc) noexcept {
  if (t.terminal[r]) return t.reward[r];
  for (std::size_t j = 0; j < actions; ++j) acc[j] = 0.0;
  const std::uint64_t end = t.row_ptr[r + 1];
  for (std::uint64_t k = t.row_ptr[r]; k < end; ++k) {
    const double w = t.weight[k];
    const double* row = theta + static_cast<std::size_t>(t.col[k]) * actions;
    for (std::size_t j = 0; j < actions; ++j) acc[j] += w * row[j];
  }
  double best = acc[0];
  for (std::size_t j = 1; j < actions; ++j) best = acc[j] > best ? acc[j] : best;
  return t.reward[r] + gamma * best;
}

inline double abs_diff(double a, double b) noexcept { return a > b ? a - b : b - a; }

}  // namespace fuzzyq::kernels::detail

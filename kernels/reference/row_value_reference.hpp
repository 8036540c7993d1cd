// SPDX-License-Identifier: MIT
#pragma once

// Line 4 of Algorithm 1 for one row, as the paper writes it: for each action a, the
// membership-weighted sum of theta; the best of those; reward plus gamma times it. The self rule
// (row_rule.hpp) solves the row's own term instead. a * b + c goes through madd() so that the
// oracle rounds as the fast kernels do, fused or not.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "../src/madd.hpp"
#include "../src/self_row.hpp"
#include "fuzzyq/kernels/csr_view.hpp"
#include "fuzzyq/kernels/expected_stencil_view.hpp"
#include "fuzzyq/kernels/row_rule.hpp"
#include "fuzzyq/kernels/stencil_view.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::reference {

using detail::madd;

// The row's value from its corners (state index, weight) by `rule`; theta is row-major.
inline double row_value_from(const std::vector<std::size_t>& index,
                             const std::vector<double>& weight, double reward, std::size_t actions,
                             double gamma, const double* theta, std::size_t r, RowRule rule) {
  std::vector<double> q(actions);
  for (std::size_t a = 0; a < actions; ++a) {
    double s = 0.0;
    for (std::size_t c = 0; c < index.size(); ++c)
      s = madd(weight[c], theta[index[c] * actions + a], s);
    q[a] = s;
  }
  if (rule == RowRule::paper) {
    double best = q[0];
    for (std::size_t a = 1; a < actions; ++a) best = q[a] > best ? q[a] : best;
    return madd(gamma, best, reward);
  }
  const std::size_t i = r / actions, j = r % actions;
  double w = 0.0;  // the weight of state i itself among the corners
  for (std::size_t c = 0; c < index.size(); ++c) w += index[c] == i ? weight[c] : 0.0;
  double other = -std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < actions; ++a) other = a != j && q[a] > other ? q[a] : other;
  return detail::self_row_value(reward, gamma, q[j], w, theta[r], other, actions > 1);
}

template <class W>
double row_value(const CsrViewOf<W>& table, std::size_t actions, double gamma, const double* theta,
                 std::size_t r, RowRule rule = RowRule::paper) {
  if (table.terminal[r]) return table.reward[r];
  std::vector<std::size_t> index;
  std::vector<double> weight;
  for (std::uint64_t k = table.row_ptr[r]; k < table.row_ptr[r + 1]; ++k) {
    index.push_back(static_cast<std::size_t>(table.col[k]));
    weight.push_back(static_cast<double>(table.weight[k]));
  }
  return row_value_from(index, weight, table.reward[r], actions, gamma, theta, r, rule);
}

// Corner c of the cell: bit (d - 1 - k) of c says lower or upper along dimension k.
inline double row_value(const StencilView& table, std::size_t actions, double gamma,
                        const double* theta, std::size_t r, RowRule rule = RowRule::paper) {
  if (table.is_terminal(r)) return table.reward[r];
  const std::size_t d = table.dims;
  const std::size_t corners = std::size_t{1} << d;
  std::vector<std::size_t> index(corners);
  std::vector<double> weight(corners);
  for (std::size_t c = 0; c < corners; ++c) {
    std::int64_t i = table.base[r];
    double w = 1.0;
    for (std::size_t k = 0; k < d; ++k) {
      const bool upper = (c >> (d - 1 - k)) & 1U;
      const double f = table.frac[r * d + k];
      i += upper ? table.step(r, k) : 0;
      w *= upper ? f : 1.0 - f;
    }
    index[c] = static_cast<std::size_t>(i);
    weight[c] = w;
  }
  return row_value_from(index, weight, table.reward[r], actions, gamma, theta, r, rule);
}

// A stochastic table's row: the probability-weighted sum of its sub-rows' values (node-major),
// sample by sample from 0 (the paper's rule; the sweeps refuse the self rule before they get here).
inline double row_value(const ExpectedStencilView& table, std::size_t actions, double gamma,
                        const double* theta, std::size_t r, RowRule rule = RowRule::paper) {
  const std::size_t k = table.samples(), rows = table.rows();
  double value = 0.0;
  for (std::size_t s = 0; s < k; ++s) {
    value = madd(table.probability[s],
                 row_value(table.sub, actions, gamma, theta, s * rows + r, rule), value);
  }
  return value;
}

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::reference

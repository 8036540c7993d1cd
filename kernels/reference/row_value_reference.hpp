// SPDX-License-Identifier: MIT
#pragma once

// Line 4 of Algorithm 1 for one row, as the paper writes it: for each action a, the
// membership-weighted sum of theta; the best of those; reward plus gamma times it. a * b + c goes
// through madd() so that the oracle rounds as the fast kernels do, fused or not.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "../src/madd.hpp"
#include "fuzzyq/kernels/csr_view.hpp"
#include "fuzzyq/kernels/stencil_view.hpp"

namespace fuzzyq::kernels::reference {

using detail::madd;

template <class W>
double row_value(const CsrViewOf<W>& table, std::size_t actions, double gamma, const double* theta,
                 std::size_t r) {
  if (table.terminal[r]) return table.reward[r];
  double best = 0.0;
  for (std::size_t a = 0; a < actions; ++a) {
    double q = 0.0;
    for (std::uint64_t k = table.row_ptr[r]; k < table.row_ptr[r + 1]; ++k) {
      q = madd(static_cast<double>(table.weight[k]),
               theta[static_cast<std::size_t>(table.col[k]) * actions + a], q);
    }
    if (a == 0 || q > best) best = q;
  }
  return madd(gamma, best, table.reward[r]);
}

// Corner c of the cell: bit (d - 1 - k) of c says lower or upper along dimension k.
inline double row_value(const StencilView& table, std::size_t actions, double gamma,
                        const double* theta, std::size_t r) {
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
  double best = 0.0;
  for (std::size_t a = 0; a < actions; ++a) {
    double q = 0.0;
    for (std::size_t c = 0; c < corners; ++c) q = madd(weight[c], theta[index[c] * actions + a], q);
    if (a == 0 || q > best) best = q;
  }
  return madd(gamma, best, table.reward[r]);
}

}  // namespace fuzzyq::kernels::reference

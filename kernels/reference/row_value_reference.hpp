// SPDX-License-Identifier: MIT
#pragma once

// Line 4 of Algorithm 1 for one row, as the paper writes it: for each action a, the
// membership-weighted sum of theta; the best of those; reward plus gamma times it.
#include <cstddef>
#include <cstdint>

#include "fuzzyq/kernels/csr_view.hpp"

namespace fuzzyq::kernels::reference {

inline double row_value(const CsrView& table, std::size_t actions, double gamma,
                        const double* theta, std::size_t r) {
  if (table.terminal[r]) return table.reward[r];
  double best = 0.0;
  for (std::size_t a = 0; a < actions; ++a) {
    double q = 0.0;
    for (std::uint64_t k = table.row_ptr[r]; k < table.row_ptr[r + 1]; ++k) {
      q += table.weight[k] * theta[static_cast<std::size_t>(table.col[k]) * actions + a];
    }
    if (a == 0 || q > best) best = q;
  }
  return table.reward[r] + gamma * best;
}

}  // namespace fuzzyq::kernels::reference

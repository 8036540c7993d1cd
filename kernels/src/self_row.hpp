// SPDX-License-Identifier: MIT
#pragma once

// The self rule's value of one row (row_rule.hpp), shared by the fast kernels and their reference
// twins so that both round alike: b = q_own - w theta_own, t = max((rho + gamma b) / (1 - gamma
// w), rho + gamma c), or the first branch alone when the row has no other action.
#include "madd.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail {

inline double self_row_value(double rho, double gamma, double q_own, double w, double theta_own,
                             double c_other, bool has_other) noexcept {
  const double b = madd(-w, theta_own, q_own);
  const double own = madd(gamma, b, rho) / madd(-gamma, w, 1.0);
  if (!has_other) return own;
  const double other = madd(gamma, c_other, rho);
  return own > other ? own : other;
}

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail

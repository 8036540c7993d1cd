// SPDX-License-Identifier: MIT
#pragma once

// What a model does with a state component that leaves its range after a step: wrap it (an angle)
// or clip it (a saturation). Shared by the built-in models and the expression models.
#include <cmath>

namespace fuzzyq {

// x wrapped into [lower, upper) as MATLAB writes it, lower + mod(x - lower, upper - lower) with
// mod(a, p) = a - floor(a / p) p; for an angle on [-pi, pi) that is mod(x + pi, 2 pi) - pi.
// Rounding can put the result on `upper` itself, which is `lower` again. NaN stays NaN, so that
// the compiler's finiteness check still sees it.
[[nodiscard]] inline double wrap_into(double x, double lower, double upper) noexcept {
  const double p = upper - lower;
  const double a = x - lower;
  const double y = lower + (a - std::floor(a / p) * p);
  return y >= upper ? lower : y;
}

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

// The split9 bodies are in every copy of the kernels but the lean baseline of a build that
// dispatches (kernels/src/target.hpp), which ctest's cpu.baseline entry runs the suite on. A test
// of those bodies asks this first: on that copy it checks the refusal instead, and ends.
#include <catch2/catch.hpp>
#include <cstddef>
#include <vector>

#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"

namespace fuzzyq::test {

// Whether the active copy sweeps `view` in the split9 layout. Where split9 fits the table but
// this copy has no body for it, checks that the layout is not preferred and that a sweep in it is
// refused, naming why.
inline bool split9_sweeps(const kernels::StencilView& view, std::size_t actions) {
  REQUIRE(kernels::split9_fits(view, actions));
  if (kernels::split9_sweeps_built()) {
    REQUIRE(kernels::preferred_theta_layout(view, actions) == kernels::ThetaLayout::split9);
    return true;
  }
  CHECK(kernels::preferred_theta_layout(view, actions) == kernels::ThetaLayout::row_major);
  std::vector<double> theta(view.rows()), next(view.rows());
  CHECK_THROWS_WITH(
      kernels::jacobi_sweep(view, actions, 0.9, theta, next, kernels::ThetaLayout::split9),
      Catch::Contains("no split9 body"));
  return false;
}

}  // namespace fuzzyq::test

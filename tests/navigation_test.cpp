// SPDX-License-Identifier: MIT
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "fuzzyq/problems/navigation.hpp"

using fuzzyq::DampingLandscape;
using fuzzyq::NavigationModel;

namespace {

// Eq. (11) with constant damping b is linear with constant input: per axis
//   v(t) = u/b + (v0 - u/b) e^{-bt},  c(t) = c0 + (u/b) t + (v0 - u/b)(1 - e^{-bt}) / b.
std::vector<double> closed_form(const std::vector<double>& x, const std::vector<double>& u,
                                double b, double t) {
  std::vector<double> next(4);
  for (int axis = 0; axis < 2; ++axis) {
    const double c0 = x[axis], v0 = x[2 + axis], ub = u[axis] / b;
    const double decay = std::exp(-b * t);
    next[2 + axis] = std::clamp(ub + (v0 - ub) * decay, -2.0, 2.0);
    next[axis] = std::clamp(c0 + ub * t + (v0 - ub) * (1.0 - decay) / b, -5.0, 5.0);
  }
  return next;
}

}  // namespace

TEST_CASE("uniform damping: Dormand-Prince next states match the closed form to 1e-6", "[model]") {
  const fuzzyq::Problem p = fuzzyq::navigation_uniform_problem();
  std::vector<double> next(4);
  double worst = 0.0;
  std::size_t saturated = 0;
  for (std::size_t i = 0; i < p.partition.size(); ++i) {
    const auto x = p.partition.center(i);
    for (std::size_t j = 0; j < p.actions.size(); ++j) {
      const auto u = p.actions.action(j);
      p.model->step(x, u, next);
      const auto exact = closed_form(x, u, 0.5, 0.2);
      for (int k = 0; k < 4; ++k) worst = std::max(worst, std::fabs(next[k] - exact[k]));
      if (std::fabs(exact[0]) == 5.0 || std::fabs(exact[1]) == 5.0) ++saturated;
    }
  }
  CHECK(worst < 1e-6);
  CHECK(saturated > 0);  // the saturation branch was exercised
}

TEST_CASE("reward eq. (12) is 10 exactly on the closed inf-norm ball of radius 0.1", "[model]") {
  const NavigationModel m("navigation-uniform", DampingLandscape::uniform());
  std::vector<double> next(4);
  const std::vector<double> u{0, 0};
  CHECK(m.step(std::vector<double>{0, 0, 0, 0}, u, next).reward == 10.0);
  CHECK(m.step(std::vector<double>{0.1, -0.1, 0.1, -0.1}, u, next).reward == 10.0);
  CHECK(m.step(std::vector<double>{0.1000001, 0, 0, 0}, u, next).reward == 0.0);
  CHECK(m.step(std::vector<double>{0, 0, 0, -0.11}, u, next).reward == 0.0);
  // Rewarded on the state the action is taken in, not on where it leads.
  CHECK(m.step(std::vector<double>{0.3, 0, -1, 0}, u, next).reward == 0.0);
}

TEST_CASE("varying damping has its two maxima near 8.5 at (0, -2.3) and (4.7, 1)", "[model]") {
  const DampingLandscape b = DampingLandscape::varying();
  CHECK(b(0.0, -2.3) == Approx(8.5).margin(0.01));
  CHECK(b(4.7, 1.0) == Approx(8.5).margin(0.01));
  CHECK(b(-5.0, 5.0) == Approx(0.5).margin(1e-3));
  CHECK(DampingLandscape::uniform()(1.0, 2.0) == 0.5);
}

TEST_CASE("high damping slows the point mass", "[model]") {
  const NavigationModel uniform("navigation-uniform", DampingLandscape::uniform());
  const NavigationModel varying("navigation-varying", DampingLandscape::varying());
  const std::vector<double> x{0, -2.3, 1.5, 0}, u{0, 0};
  std::vector<double> a(4), b(4);
  uniform.step(x, u, a);
  varying.step(x, u, b);
  CHECK(b[2] < 0.5 * a[2]);
}

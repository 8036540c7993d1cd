// SPDX-License-Identifier: MIT
#pragma once

// A 1-D problem whose optimal Q-function is known in closed form, for the accuracy tests:
//   x' = a x on [-1, 1], u in {0, 1}, rho(x, u) = -x^2 - u,
//   Q*(x, u) = -u - c x^2 with c = 1 / (1 - gamma a^2)
// (substitute: -x^2 - u + gamma max_u' Q*(a x, u') = -u - x^2 (1 + gamma a^2 c) = -u - c x^2).
// Q* is a parabola, so its interpolant on centres h apart misses it by at most c h^2 / 4: the
// epsilon of Proposition 4, exactly.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fuzzyq/model.hpp"
#include "fuzzyq/problem.hpp"

namespace fuzzyq::test {

class DecayModel final : public Model {
 public:
  static constexpr double a = 0.9;
  std::string name() const override { return "test-decay"; }
  std::size_t state_dim() const override { return 1; }
  std::size_t action_dim() const override { return 1; }
  Box state_bounds() const override { return {{-1.0}, {1.0}}; }
  double sample_time() const override { return 1.0; }
  double max_abs_reward() const override { return 2.0; }
  StepOutcome step(std::span<const double> x, std::span<const double> u,
                   std::span<double> next) const override {
    next[0] = a * x[0];
    return {-x[0] * x[0] - u[0], false};
  }
  static double q_star(double x, double u, double gamma) {
    return -u - x * x / (1.0 - gamma * a * a);
  }
};

inline Problem decay_problem(std::size_t centers) {
  return with_uniform_grid(
      Problem{"decay", std::make_shared<DecayModel>(),
              ProductPartition({TriangularPartition::uniform(-1, 1, 2)}), ActionGrid({{0.0, 1.0}})},
      {centers});
}

}  // namespace fuzzyq::test

// SPDX-License-Identifier: MIT
// The paper's section 5 as properties, on random averagers (random non-negative rows summing to 1).
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/model.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "random_problem.hpp"

using fuzzyq::test::max_abs_diff;
using fuzzyq::test::random_table;
using fuzzyq::test::random_vector;

namespace {

std::vector<double> ptf(const fuzzyq::TransitionTable& t, double gamma,
                        const std::vector<double>& theta) {
  std::vector<double> out(theta.size());
  fuzzyq::kernels::jacobi_sweep_reference(t.view(), t.actions(), gamma, theta, out);
  return out;
}

std::vector<double> serial_map(const fuzzyq::TransitionTable& t, double gamma,
                               std::vector<double> theta) {
  fuzzyq::kernels::gauss_seidel_sweep_reference(t.view(), t.actions(), gamma, theta);
  return theta;
}

fuzzyq::TransitionTable random_problem(std::mt19937_64& rng, int trial) {
  fuzzyq::test::RandomTableSpec spec;
  spec.states = 10 + static_cast<std::size_t>(trial % 5) * 20;
  spec.actions = 1 + static_cast<std::size_t>(trial % 4) * 2;
  spec.max_entries = 1 + static_cast<std::size_t>(trial % 16);
  return random_table(rng, spec);
}

}  // namespace

TEST_CASE("PTF and the serial sweep are gamma-contractions in the infinity norm", "[theory]") {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> g(0.0, 0.999);
  for (int trial = 0; trial < 200; ++trial) {
    const auto t = random_problem(rng, trial);
    const double gamma = g(rng);
    const auto a = random_vector(rng, t.rows(), -100, 100);
    const auto b = random_vector(rng, t.rows(), -100, 100);
    const double dist = max_abs_diff(a, b);
    CHECK(max_abs_diff(ptf(t, gamma, a), ptf(t, gamma, b)) <= gamma * dist * (1 + 1e-12));
    CHECK(max_abs_diff(serial_map(t, gamma, a), serial_map(t, gamma, b)) <=
          gamma * dist * (1 + 1e-12));
  }
}

TEST_CASE("PTF is monotone (Lemma 1)", "[theory]") {
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    const auto t = random_problem(rng, trial);
    const auto lo = random_vector(rng, t.rows(), -100, 100);
    auto hi = lo;
    const auto bump = random_vector(rng, t.rows(), 0, 10);
    for (std::size_t i = 0; i < hi.size(); ++i) hi[i] += (i % 3 == 0) ? 0.0 : bump[i];
    const auto plo = ptf(t, 0.9, lo), phi = ptf(t, 0.9, hi);
    for (std::size_t i = 0; i < plo.size(); ++i) REQUIRE(plo[i] <= phi[i]);
  }
}

TEST_CASE("from theta_0 = 0, serial stays between parallel and theta* (Proposition 3)",
          "[theory]") {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const auto t = random_problem(rng, trial);  // rewards >= 0, so 0 <= PTF(0) <= theta*
    const double gamma = 0.9;
    const auto star = fuzzyq::solve(t, fuzzyq::Variant::parallel, {gamma, 1e-13, 100000, 1}).theta;
    std::vector<double> par(t.rows(), 0.0), ser(t.rows(), 0.0);
    for (int k = 0; k < 30; ++k) {
      par = ptf(t, gamma, par);
      ser = serial_map(t, gamma, ser);
      for (std::size_t i = 0; i < par.size(); ++i) {
        REQUIRE(par[i] <= ser[i] + 1e-12);
        REQUIRE(ser[i] <= star[i] + 1e-9);
      }
    }
  }
}

TEST_CASE("serial needs no more iterations than parallel from theta_0 = 0", "[theory]") {
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 200; ++trial) {
    const auto t = random_problem(rng, trial);
    for (double gamma : {0.5, 0.9, 0.98}) {
      for (double delta : {1e-1, 1e-3, 1e-6}) {
        const fuzzyq::SolverOptions o{gamma, delta, 100000, 1};
        const auto par = fuzzyq::solve(t, fuzzyq::Variant::parallel, o);
        const auto ser = fuzzyq::solve(t, fuzzyq::Variant::serial, o);
        REQUIRE(par.converged());
        REQUIRE(ser.converged());
        INFO("trial " << trial << " gamma " << gamma << " delta " << delta);
        CHECK(ser.iterations <= par.iterations);
      }
    }
  }
}

TEST_CASE("parallel and serial reach the same fixed point, within their bounds", "[theory]") {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const auto t = random_problem(rng, trial);
    const fuzzyq::SolverOptions tight{0.9, 1e-11, 100000, 2};
    const auto par = fuzzyq::solve(t, fuzzyq::Variant::parallel, tight);
    const auto ser = fuzzyq::solve(t, fuzzyq::Variant::serial, tight);
    CHECK(max_abs_diff(par.theta, ser.theta) <= 1e-9);
    // The a-posteriori bound of a loose solve holds against the tight fixed point.
    for (auto v : {fuzzyq::Variant::parallel, fuzzyq::Variant::serial}) {
      const fuzzyq::SolverOptions loose{0.9, 0.05, 100000, 2};
      const auto r = fuzzyq::solve(t, v, loose);
      CHECK(max_abs_diff(r.theta, par.theta) <= r.error_bound() + 1e-9);
    }
    // theta* is a fixed point of PTF.
    CHECK(max_abs_diff(ptf(t, 0.9, par.theta), par.theta) <= 1e-10);
  }
}

namespace {

// A chain of n states on integer centers 0..n-1; actions move one step left, stay, or right; reward
// 1 in the goal state. On the centers every Q-function is a fixed point of FP (epsilon = 0 in
// Proposition 4), and Q* is known in closed form:
//   V*(s) = gamma^|s - g| / (1 - gamma),  Q*(s, u) = [s = g] + gamma V*(clamp(s + u)).
class ChainModel final : public fuzzyq::Model {
 public:
  ChainModel(int n, int goal) : n_(n), goal_(goal) {}
  std::string name() const override { return "test-chain"; }
  std::size_t state_dim() const override { return 1; }
  std::size_t action_dim() const override { return 1; }
  fuzzyq::Box state_bounds() const override { return {{0.0}, {n_ - 1.0}}; }
  double sample_time() const override { return 1.0; }
  double max_abs_reward() const override { return 1.0; }
  fuzzyq::StepOutcome step(std::span<const double> x, std::span<const double> u,
                           std::span<double> next) const override {
    next[0] = std::clamp(x[0] + u[0], 0.0, n_ - 1.0);
    return {x[0] == goal_ ? 1.0 : 0.0, false};
  }

 private:
  int n_, goal_;
};

}  // namespace

TEST_CASE("an exactly representable Q-function is recovered (Proposition 4, epsilon = 0)",
          "[theory]") {
  const int n = 15, goal = 9;
  std::vector<double> centers;
  for (int i = 0; i < n; ++i) centers.push_back(i);
  const fuzzyq::Problem p{"chain", std::make_shared<ChainModel>(n, goal),
                          fuzzyq::ProductPartition({fuzzyq::TriangularPartition(centers)}),
                          fuzzyq::ActionGrid({{-1, 0, 1}})};
  const auto t = fuzzyq::compile_transitions(p);
  for (auto v : {fuzzyq::Variant::parallel, fuzzyq::Variant::serial}) {
    const double gamma = 0.95;
    const auto r = fuzzyq::solve(t, v, {gamma, 1e-12, 100000, 2});
    REQUIRE(r.converged());
    double worst = 0.0;
    for (int s = 0; s < n; ++s) {
      for (int a = 0; a < 3; ++a) {
        const int next = std::clamp(s + a - 1, 0, n - 1);
        const double q =
            (s == goal ? 1.0 : 0.0) + gamma * std::pow(gamma, std::abs(next - goal)) / (1 - gamma);
        worst = std::max(worst, std::fabs(r.theta[static_cast<std::size_t>(s * 3 + a)] - q));
      }
    }
    CHECK(worst <= r.error_bound() + 1e-12);
  }
}

TEST_CASE("terminal rows keep their reward and nothing after it", "[theory]") {
  // State 0 loops on itself with reward 1 but is terminal: its value is 1, not 1 / (1 - gamma).
  const fuzzyq::TransitionTable t(1, 1, {0, 1}, {0}, {1.0}, {1.0}, {1});
  const auto r = fuzzyq::solve(t, fuzzyq::Variant::parallel, {0.9, 1e-9, 100, 1});
  CHECK(r.theta[0] == 1.0);
  CHECK(r.iterations == 2);
}

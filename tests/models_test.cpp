// SPDX-License-Identifier: MIT
// The classic benchmarks against transitions computed by hand from the toolbox's equations, and
// the registry that builds them.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "fuzzyq/integrators.hpp"
#include "fuzzyq/linear_system.hpp"
#include "fuzzyq/problems/car_on_hill.hpp"
#include "fuzzyq/problems/dc_motor.hpp"
#include "fuzzyq/problems/pendulum_swingup.hpp"
#include "fuzzyq/problems/registry.hpp"
#include "fuzzyq/state_limits.hpp"

using Catch::Matchers::Contains;
using std::numbers::pi;

namespace {
struct Step {
  std::vector<double> next;
  fuzzyq::StepOutcome outcome;
};
Step step(const fuzzyq::Problem& p, std::vector<double> x, std::vector<double> u) {
  Step s{std::vector<double>(x.size()), {}};
  s.outcome = p.model->step(x, u, s.next);
  return s;
}
}  // namespace

TEST_CASE("pendulum swing-up: one RK4 step of the toolbox's equation", "[model]") {
  const auto p = fuzzyq::make_problem("pendulum-swingup");
  // From hanging at rest with the full positive voltage.
  const Step s = step(p, {-pi, 0.0}, {3.0});
  CHECK(s.next[0] == -3.1404880151955745);
  CHECK(s.next[1] == 0.44115847337903019);
  CHECK(s.outcome.reward == -58.348022005446786);  // -(5 pi^2) - 3^2
  CHECK_FALSE(s.outcome.terminal);
  // The angle wraps into [-pi, pi): a step down through -pi comes back near +pi.
  const Step w = step(p, {-pi, -10.0}, {0.0});
  CHECK(w.next[0] > 3.0);
  CHECK(w.next[0] < pi);
  // The velocity is clipped at 15 pi, and the voltage saturated at 3 V (so 30 V acts as 3 V, and
  // the reward is charged for the 3 V applied).
  CHECK(step(p, {0.0, 15 * pi}, {3.0}).next[1] == 15 * pi);
  const Step big = step(p, {-pi, 0.0}, {30.0});
  CHECK(big.next == s.next);
  CHECK(big.outcome.reward == s.outcome.reward);
  // Upright and nearly still is the goal set.
  CHECK(p.model->has_goal());
  CHECK(p.model->in_goal(std::vector<double>{0.05, -0.2}));
  CHECK_FALSE(p.model->in_goal(std::vector<double>{0.05, 2.0}));
  CHECK_FALSE(p.model->in_goal(std::vector<double>{-pi, 0.0}));
}

TEST_CASE("car on the hill: RK4 substeps, and reward and terminal on the next state", "[model]") {
  const auto p = fuzzyq::make_problem("car-on-hill");
  const Step s = step(p, {0.0, 0.0}, {4.0});
  CHECK(s.next[0] == -0.014545987326542265);
  CHECK(s.next[1] == -0.29132390693854965);
  CHECK(s.outcome.reward == 0.0);
  CHECK_FALSE(s.outcome.terminal);
  // Leaving on the right at an admissible speed: +1, terminal, the goal.
  const Step right = step(p, {0.95, 2.0}, {4.0});
  REQUIRE(right.next[0] > 1.0);
  CHECK(std::fabs(right.next[1]) <= 3.0);
  CHECK(right.outcome.reward == 1.0);
  CHECK(right.outcome.terminal);
  CHECK(p.model->in_goal(right.next));
  // Leaving on the left: -1, terminal, not the goal.
  const Step left = step(p, {-0.98, -2.0}, {-4.0});
  REQUIRE(left.next[0] < -1.0);
  CHECK(left.outcome.reward == -1.0);
  CHECK(left.outcome.terminal);
  CHECK_FALSE(p.model->in_goal(left.next));
  // Too fast: -1 wherever the car is.
  const Step fast = step(p, {0.0, 2.99}, {4.0});
  if (std::fabs(fast.next[1]) > 3.0) {
    CHECK(fast.outcome.reward == -1.0);
    CHECK(fast.outcome.terminal);
  }
}

TEST_CASE("DC motor: the exact zero-order hold and the clipped or wrapped angle", "[model]") {
  const auto p = fuzzyq::make_problem("dc-motor");
  const auto& m = dynamic_cast<const fuzzyq::DcMotorModel&>(*p.model);
  const auto& a = m.discrete().a;
  CHECK(a[0] == Approx(1.0).margin(1e-15));
  CHECK(a[1] == Approx(0.004883999025169578).margin(1e-15));
  CHECK(a[2] == Approx(0.0).margin(1e-15));
  CHECK(a[3] == Approx(0.9539612481755408).margin(1e-15));
  // B_d against the closed form of a first-order velocity lag:
  // B_d = [k (Ts - (1 - e^{-c Ts}) / c) / c, k (1 - e^{-c Ts}) / c] with c = b/J + K^2/(R J).
  const double J = 3.24e-5, b = 3e-6, K = 53.6e-3, R = 9.5, Ts = 0.005;
  const double c = b / J + K * K / (R * J), k = K / (R * J);
  CHECK(m.discrete().b[1] == Approx(k * (1 - std::exp(-c * Ts)) / c).epsilon(1e-13));
  CHECK(m.discrete().b[0] == Approx(k * (Ts - (1 - std::exp(-c * Ts)) / c) / c).epsilon(1e-12));
  // The reward of the state the action is taken in: -x' diag(5, 0.01) x - 0.01 u^2.
  const Step s = step(p, {1.0, 2.0}, {5.0});
  CHECK(s.outcome.reward == Approx(-(5.0 + 0.01 * 4.0) - 0.01 * 25.0).epsilon(1e-15));
  CHECK(s.next[0] == Approx(a[0] * 1.0 + a[1] * 2.0 + m.discrete().b[0] * 5.0).epsilon(1e-15));
  CHECK_FALSE(p.model->has_goal());
  // Past +pi the plain motor clips the angle, the wrapping one wraps it to near -pi.
  const auto w = fuzzyq::make_problem("dc-motor-wrap");
  const Step clipped = step(p, {3.1, 40.0}, {10.0});
  const Step wrapped = step(w, {3.1, 40.0}, {10.0});
  CHECK(clipped.next[0] == pi);
  const double unclipped = a[0] * 3.1 + a[1] * 40.0 + m.discrete().b[0] * 10.0;
  REQUIRE(unclipped > pi);
  CHECK(wrapped.next[0] == Approx(unclipped - 2 * pi).margin(1e-12));
  CHECK(wrapped.next[0] < -2.9);  // 3.32 less one turn
  CHECK(wrapped.next[1] == clipped.next[1]);
}

TEST_CASE("wrap_into is MATLAB's mod(x - lower, upper - lower) + lower", "[model]") {
  CHECK(fuzzyq::wrap_into(pi, -pi, pi) == -pi);
  CHECK(fuzzyq::wrap_into(-pi, -pi, pi) == -pi);
  CHECK(fuzzyq::wrap_into(3 * pi / 2, -pi, pi) == Approx(-pi / 2).margin(1e-15));
  CHECK(fuzzyq::wrap_into(-7.0, -pi, pi) == Approx(-7.0 + 2 * pi).margin(1e-15));
  CHECK(std::isnan(fuzzyq::wrap_into(NAN, -pi, pi)));
}

TEST_CASE("RK4 integrates an exponential to fourth order", "[model]") {
  // x' = -x over 1 s: the error falls by 2^4 per halving of the step.
  const auto error = [](std::size_t substeps) {
    double x[1] = {1.0};
    fuzzyq::runge_kutta4([](std::span<const double> y, std::span<double> dy) { dy[0] = -y[0]; }, x,
                         1.0, substeps);
    return std::fabs(x[0] - std::exp(-1.0));
  };
  CHECK(error(20) / error(40) == Approx(16.0).epsilon(0.05));
}

TEST_CASE("Dormand-Prince over a run-time state takes the steps its tolerances need", "[model]") {
  // x' = -x/2 + 1 over one 0.1 s step: smooth and slow, so the first trial step passes at once.
  // Each try costs 6 right-hand-side calls after the first (FSAL); a stepper that shrank the step
  // for phantom components would make hundreds of thousands.
  for (const std::size_t d : {std::size_t{1}, std::size_t{3}, std::size_t{16}}) {
    std::vector<double> x(d, 0.0);
    std::size_t calls = 0;
    fuzzyq::dormand_prince(
        [&](std::span<const double> y, std::span<double> dy) {
          ++calls;
          REQUIRE(y.size() == d);
          REQUIRE(dy.size() == d);
          for (std::size_t i = 0; i < d; ++i) dy[i] = -y[i] / 2 + 1;
        },
        std::span<double>(x), 0.1, 1e-6, 1e-9);
    CHECK(calls == 7);
    for (double xi : x) CHECK(xi == Approx(2.0 - 2.0 * std::exp(-0.05)).epsilon(1e-9));
  }
}

TEST_CASE("zero_order_hold of a double integrator is the textbook one", "[model]") {
  const double a[] = {0, 1, 0, 0}, b[] = {0, 1};
  const auto d = fuzzyq::zero_order_hold(a, b, 2, 1, 0.1);
  CHECK(d.a == std::vector<double>{1, 0.1, 0, 1});
  CHECK(d.b[0] == Approx(0.005).epsilon(1e-14));
  CHECK(d.b[1] == Approx(0.1).epsilon(1e-14));
  CHECK_THROWS_WITH(fuzzyq::zero_order_hold(a, b, 2, 2, 0.1),
                    Contains("for n = 2 states and m = 2"));
}

TEST_CASE("the registry builds every problem and checks parameters", "[model][registry]") {
  for (const auto& name : fuzzyq::problem_names()) {
    const auto p = fuzzyq::make_problem(name);
    CHECK(p.model->name() == name);
    CHECK(p.partition.dims() == p.model->state_dim());
    // Every parameter the registry lists, the model reports back with its value.
    const auto& entry = fuzzyq::builtin_problem(name);
    const auto reported = p.model->parameters();
    for (const auto& spec : entry.parameters) {
      const auto it = std::find_if(reported.begin(), reported.end(),
                                   [&](const auto& kv) { return kv.first == spec.name; });
      REQUIRE(it != reported.end());
      CHECK(it->second == spec.value);
    }
  }
  CHECK_THROWS_WITH(fuzzyq::make_problem("nowhere"), Contains("unknown problem 'nowhere'"));
  CHECK_THROWS_WITH(fuzzyq::make_problem("pendulum-swingup", {{"mass", -1.0}}),
                    Contains("parameter 'mass' of problem 'pendulum-swingup' is -1"));
  CHECK_THROWS_WITH(fuzzyq::make_problem("car-on-hill", {{"substeps", 2.5}}),
                    Contains("must be a whole number"));
  CHECK_THROWS_WITH(fuzzyq::make_problem("dc-motor", {{"masss", 1.0}}),
                    Contains("has no parameter 'masss' (known: inertia"));
  // An override reaches the model.
  const auto heavy = fuzzyq::make_problem("car-on-hill", {{"mass", 2.0}});
  CHECK(heavy.model->parameters()[0] == std::pair<std::string, double>{"mass", 2.0});
}

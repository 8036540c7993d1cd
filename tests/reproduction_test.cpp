// SPDX-License-Identifier: MIT
// The paper's experiment (section 6.1): gamma 0.98, delta 0.01, theta_0 = 0. The paper reports
// parallel 343 and serial 339 iterations; these counts are pinned here, as HiGHS pins its own.
#include <catch2/catch.hpp>
#include <cmath>

#include "fuzzyq/policy.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "random_problem.hpp"

using fuzzyq::Variant;

TEST_CASE("uniform landscape: parallel 343 and serial 339 iterations, as in the paper",
          "[regression]") {
  const auto problem = fuzzyq::navigation_uniform_problem();
  const auto table = fuzzyq::compile_transitions(problem);
  const fuzzyq::SolverOptions paper{0.98, 0.01, 1000, 0};
  const auto par = fuzzyq::solve(table, Variant::parallel, paper);
  const auto ser = fuzzyq::solve(table, Variant::serial, paper);
  CHECK(par.iterations == 343);
  CHECK(ser.iterations == 339);
  CHECK(par.converged());
  CHECK(ser.converged());
  CHECK(par.deltas.size() == 343);
  // Why 343: the goal center with u = 0 stays put and earns 10 every step, so its entry changes by
  // exactly 10 gamma^(tau-1) in sweep tau, the most the contraction allows (docs/REPRODUCTION.md).
  for (std::size_t k = 0; k < par.deltas.size(); ++k) {
    CHECK(par.deltas[k] == Approx(10.0 * std::pow(0.98, static_cast<double>(k))).margin(1e-12));
  }

  // Both land on the same theta within their bounds ...
  const double apart = fuzzyq::test::max_abs_diff(par.theta, ser.theta);
  CHECK(apart <= par.error_bound() + ser.error_bound());
  // ... and choose the same action at every center.
  CHECK(fuzzyq::center_actions(problem, par.theta) == fuzzyq::center_actions(problem, ser.theta));

  // The parallel result is bitwise the same on any number of threads.
  for (int threads : {1, 2, 4}) {
    const auto again = fuzzyq::solve(table, Variant::parallel, {0.98, 0.01, 1000, threads});
    CHECK(again.theta == par.theta);
    CHECK(again.deltas == par.deltas);
  }
}

TEST_CASE("varying landscape: iteration counts with our centers", "[regression]") {
  const auto problem = fuzzyq::navigation_varying_problem();
  const auto table = fuzzyq::compile_transitions(problem);
  const fuzzyq::SolverOptions paper{0.98, 0.01, 1000, 0};
  const auto par = fuzzyq::solve(table, Variant::parallel, paper);
  const auto ser = fuzzyq::solve(table, Variant::serial, paper);
  // The paper's centers for 6.2 are only drawn (Fig. 3); with ours (docs/REPRODUCTION.md) the
  // counts are these.
  CHECK(par.iterations == 343);
  CHECK(ser.iterations == 338);
  CHECK(fuzzyq::test::max_abs_diff(par.theta, ser.theta) <= par.error_bound() + ser.error_bound());
}

TEST_CASE("iteration counts of every shipped problem, pinned", "[regression]") {
  // The HiGHS habit: a change that moves any of these is a change in the method's results.
  // Parallel, serial in row order (c), serial in the toolbox's order (matlab), on the problems'
  // own grids and solver settings.
  struct Pin {
    const char* problem;
    int parallel, serial_c, serial_matlab;
  };
  for (const Pin& pin :
       {Pin{"navigation-uniform", 343, 339, 339}, Pin{"navigation-varying", 343, 338, 338},
        Pin{"dc-motor", 69, 62, 61}, Pin{"dc-motor-wrap", 67, 58, 59},
        Pin{"pendulum-swingup", 268, 262, 262}, Pin{"car-on-hill", 46, 32, 28}}) {
    INFO(pin.problem);
    const auto def = fuzzyq::builtin_definition(pin.problem);
    const auto m = fuzzyq::compile_model(def.problem);
    fuzzyq::SolverOptions o = def.options;
    const auto par = fuzzyq::solve(m, fuzzyq::Variant::parallel, o);
    const auto ser = fuzzyq::solve(m, fuzzyq::Variant::serial, o);
    o.serial_order = fuzzyq::SerialOrder::matlab;
    const auto mat = fuzzyq::solve(m, fuzzyq::Variant::serial, o);
    CHECK(par.iterations == pin.parallel);
    CHECK(ser.iterations == pin.serial_c);
    CHECK(mat.iterations == pin.serial_matlab);
    // Proposition 3 in either order, and one fixed point for all (within the bounds).
    CHECK(ser.iterations <= par.iterations);
    CHECK(mat.iterations <= par.iterations);
    CHECK(fuzzyq::test::max_abs_diff(ser.theta, par.theta) <=
          ser.error_bound() + par.error_bound());
    CHECK(fuzzyq::test::max_abs_diff(mat.theta, par.theta) <=
          mat.error_bound() + par.error_bound());
  }
}

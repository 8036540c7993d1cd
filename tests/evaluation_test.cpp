// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>
#include <cmath>

#include "batched_model.hpp"
#include "fuzzyq/evaluation.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

TEST_CASE("the horizon meets the precision and no more", "[evaluation]") {
  const std::size_t k = fuzzyq::horizon_for_precision(0.01, 0.98, 10.0);
  // gamma^K max|rho| / (1 - gamma) <= epsilon, and K - 1 would not do.
  CHECK(std::pow(0.98, k) * 10.0 / 0.02 <= 0.01);
  CHECK(std::pow(0.98, k - 1) * 10.0 / 0.02 > 0.01);
  CHECK(fuzzyq::horizon_for_precision(0.5, 0.0, 10.0) == 1);
  CHECK_THROWS_WITH(fuzzyq::horizon_for_precision(0.0, 0.9, 1.0),
                    Catch::Matchers::Contains("epsilon = 0"));
}

TEST_CASE("evaluation is the same on 1, 2 and 4 threads", "[evaluation]") {
  const auto p = fuzzyq::navigation_uniform_problem();
  const auto theta = fuzzyq::solve(fuzzyq::compile_model(p), fuzzyq::Variant::serial, {}).theta;
  const fuzzyq::InterpolatedPolicy interp(p, theta);
  const fuzzyq::GreedyPolicy crisp(p, theta);
  const auto starts = fuzzyq::grid_of_starts(p.model->state_bounds(), {4, 4, 2, 1});
  REQUIRE(starts.size() == 32);
  CHECK(starts[1] == std::vector<double>{-5, -5, 2, 0});  // the last dimension fastest; 1 -> middle
  for (const fuzzyq::Policy* policy :
       {static_cast<const fuzzyq::Policy*>(&interp), static_cast<const fuzzyq::Policy*>(&crisp)}) {
    const auto one = fuzzyq::evaluate_policy(*p.model, *policy, starts, {0.98, 0.01, 1});
    for (int threads : {2, 4}) {
      const auto many = fuzzyq::evaluate_policy(*p.model, *policy, starts, {0.98, 0.01, threads});
      REQUIRE(many.starts.size() == one.starts.size());
      for (std::size_t s = 0; s < starts.size(); ++s) {
        CHECK(many.starts[s].discounted_return == one.starts[s].discounted_return);
        CHECK(many.starts[s].reached_goal == one.starts[s].reached_goal);
        CHECK(many.starts[s].steps_to_goal == one.starts[s].steps_to_goal);
      }
      CHECK(many.mean_return == one.mean_return);
    }
    CHECK(one.min_return <= one.mean_return);
    CHECK(one.mean_return <= one.max_return);
  }
  // The interpolated policy reaches the goal from every start of this grid.
  CHECK(fuzzyq::evaluate_policy(*p.model, interp, starts, {}).fraction_reaching_goal == 1.0);
}

TEST_CASE("evaluation follows the model's goal set and stops at terminal states",
          "[evaluation][terminal]") {
  const auto def = fuzzyq::builtin_definition("car-on-hill");
  const auto theta =
      fuzzyq::solve(fuzzyq::compile_model(def.problem), fuzzyq::Variant::serial, def.options).theta;
  const fuzzyq::GreedyPolicy crisp(def.problem, theta);
  // From rest in the valley the car swings back once and leaves on the right.
  const auto ev =
      fuzzyq::evaluate_policy(*def.problem.model, crisp, {{-0.5, 0.0}}, {0.95, 0.01, 1});
  REQUIRE(ev.has_goal);
  const auto& o = ev.starts[0];
  CHECK(o.reached_goal);
  CHECK(o.terminated);
  CHECK(o.steps == o.steps_to_goal);  // the run ends on the step that reaches the goal
  CHECK(o.steps < ev.horizon);
  // The only reward is +1 on that last transition: the return is gamma^(k - 1).
  CHECK(o.discounted_return ==
        Approx(std::pow(0.95, static_cast<double>(o.steps - 1))).epsilon(1e-12));
  CHECK(ev.fraction_reaching_goal == 1.0);
  CHECK(ev.fraction_terminated == 1.0);
  // A model without a goal set reports none reached, and says it has none.
  const auto dc = fuzzyq::builtin_definition("dc-motor");
  const auto dc_theta =
      fuzzyq::solve(fuzzyq::compile_model(dc.problem), fuzzyq::Variant::serial, dc.options).theta;
  const fuzzyq::GreedyPolicy dc_policy(dc.problem, dc_theta);
  const auto none =
      fuzzyq::evaluate_policy(*dc.problem.model, dc_policy, {{1.0, 0.0}}, {0.95, 0.01, 1});
  CHECK_FALSE(none.has_goal);
  CHECK_FALSE(none.starts[0].reached_goal);
  CHECK_FALSE(none.starts[0].terminated);
  CHECK(none.starts[0].steps == none.horizon);
}

TEST_CASE("a run whose reward leaves the declared bound is refused, not evaluated",
          "[evaluation][validation]") {
  // |reward| = |sin(2 pi x)| is 0 at every center, so the compiler's check passes; a start between
  // centers meets 1, above the declared 0.5, and the horizon resting on 0.5 would be too short.
  const auto def = fuzzyq::parse_problem_file(R"toml(
[model]
kind = "map"
sample_time = 1
next = ["x"]
reward = "sin(2*_pi*x)"
max_abs_reward = 0.5
[[state]]
name = "x"
bounds = [-1, 1]
linspace = 5
[[action]]
name = "u"
values = [0, 1]
)toml",
                                              "bounded.toml");
  const auto theta =
      fuzzyq::solve(fuzzyq::compile_model(def.problem), fuzzyq::Variant::serial, {}).theta;
  const fuzzyq::GreedyPolicy crisp(def.problem, theta);
  CHECK_NOTHROW(fuzzyq::evaluate_policy(*def.problem.model, crisp, {{0.5}}, {0.9, 0.01, 1}));
  CHECK_THROWS_WITH(
      fuzzyq::evaluate_policy(*def.problem.model, crisp, {{0.25}}, {0.9, 0.01, 1}),
      Catch::Matchers::Contains("declares max_abs_reward = 0.5, but its reward is 1 at step 0 "
                                "of the run from [0.25]") &&
          Catch::Matchers::Contains("declare at least 1"));
}

TEST_CASE("a model of expensive calls is evaluated in lockstep, to the same numbers",
          "[evaluation]") {
  for (const char* name : {"car-on-hill", "navigation-uniform"}) {
    const auto def = fuzzyq::builtin_definition(name);
    const auto theta =
        fuzzyq::solve(fuzzyq::compile_model(def.problem), fuzzyq::Variant::serial, def.options)
            .theta;
    const fuzzyq::InterpolatedPolicy policy(def.problem, theta);
    const auto starts =
        fuzzyq::grid_of_starts(def.problem.model->state_bounds(),
                               std::vector<std::size_t>(def.problem.partition.dims(), 5));
    const fuzzyq::testing::BatchedModel batched(def.problem.model, 100);
    const fuzzyq::EvaluationOptions o{def.options.gamma, 0.01, 2};
    const auto each = fuzzyq::evaluate_policy(*def.problem.model, policy, starts, o);
    const auto lockstep = fuzzyq::evaluate_policy(batched, policy, starts, o);
    REQUIRE(lockstep.starts.size() == each.starts.size());
    for (std::size_t s = 0; s < starts.size(); ++s) {
      const auto &a = each.starts[s], &b = lockstep.starts[s];
      CHECK(b.x0 == a.x0);
      CHECK(b.discounted_return == a.discounted_return);
      CHECK(b.reached_goal == a.reached_goal);
      CHECK(b.steps_to_goal == a.steps_to_goal);
      CHECK(b.terminated == a.terminated);
      CHECK(b.steps == a.steps);
    }
    CHECK(lockstep.mean_return == each.mean_return);
    // One call per block of the runs still going, per step: at most a horizon of them for these
    // 25 or 625 starts in blocks of 100.
    const std::size_t blocks = (starts.size() + 99) / 100;
    CHECK(batched.sizes().size() <= each.horizon * blocks);
  }
}

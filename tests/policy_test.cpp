// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>
#include <cmath>
#include <optional>
#include <random>

#include "fuzzyq/policy.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/simulation.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/warm_start.hpp"
#include "random_problem.hpp"

namespace {

struct Solved {
  fuzzyq::Problem problem = fuzzyq::navigation_uniform_problem();
  std::vector<double> theta;
  Solved() {
    const auto table = fuzzyq::compile_transitions(problem);
    theta = fuzzyq::solve(table, fuzzyq::Variant::serial, {}).theta;
  }
};

const Solved& solved() {
  static const Solved s;
  return s;
}

}  // namespace

TEST_CASE("at the centers both policies take the center's best action", "[policy]") {
  const auto& s = solved();
  const fuzzyq::GreedyPolicy crisp(s.problem, s.theta);
  const fuzzyq::InterpolatedPolicy interp(s.problem, s.theta);
  const std::size_t m = s.problem.actions.size();
  std::vector<double> uc(2), ui(2);
  for (std::size_t i = 0; i < s.problem.partition.size(); ++i) {
    const auto x = s.problem.partition.center(i);
    std::size_t best = 0;
    for (std::size_t j = 1; j < m; ++j)
      best = s.theta[i * m + j] > s.theta[i * m + best] ? j : best;
    CHECK(crisp.action_index(x) == best);
    crisp.act(x, uc);
    interp.act(x, ui);
    CHECK(uc == s.problem.actions.action(best));
    CHECK(ui == uc);
  }
}

TEST_CASE("between centers the interpolated policy blends the centers' actions", "[policy]") {
  const auto& s = solved();
  const fuzzyq::InterpolatedPolicy interp(s.problem, s.theta);
  // Halfway between two centers that differ only in cx, the action is the mean of theirs.
  const auto& part = s.problem.partition;
  const std::size_t a = 2 * part.stride(0) + 4 * part.stride(1) + 1 * part.stride(2) + 1;
  const std::size_t b = a + part.stride(0);
  const auto xa = part.center(a), xb = part.center(b);
  std::vector<double> mid(4), ua(2), ub(2), um(2);
  for (int k = 0; k < 4; ++k) mid[k] = 0.5 * (xa[k] + xb[k]);
  interp.act(xa, ua);
  interp.act(xb, ub);
  interp.act(mid, um);
  for (int k = 0; k < 2; ++k) CHECK(um[k] == Approx(0.5 * (ua[k] + ub[k])).margin(1e-14));
}

TEST_CASE("the interpolated policy brings the mass from each corner into the goal within 15 s",
          "[policy][simulation]") {
  const auto& s = solved();
  const fuzzyq::InterpolatedPolicy interp(s.problem, s.theta);
  for (double cx : {-5.0, 5.0}) {
    for (double cy : {-5.0, 5.0}) {
      const std::vector<double> x0{cx, cy, 0, 0};
      const auto t = fuzzyq::simulate(*s.problem.model, interp, x0, 75, 0.98);  // 15 s at Ts 0.2
      REQUIRE(t.steps() == 75);
      // In the goal box for good from some step on.
      std::size_t first_for_good = t.steps() + 1;
      for (std::size_t k = t.steps() + 1; k-- > 0;) {
        bool in = true;
        for (int d = 0; d < 4; ++d) in = in && std::fabs(t.states[k * 4 + d]) <= 0.1;
        if (!in) break;
        first_for_good = k;
      }
      INFO("corner (" << cx << ", " << cy << ")");
      CHECK(first_for_good < t.steps());
      // The return is eq. (1) of the rewards the run collected.
      double ret = 0.0, disc = 1.0;
      for (double r : t.rewards) {
        ret += disc * r;
        disc *= 0.98;
      }
      CHECK(t.discounted_return == Approx(ret).epsilon(1e-14));
      CHECK(t.discounted_return > 0.0);
    }
  }
}

TEST_CASE("a theta of the wrong size is refused", "[policy]") {
  const auto p = fuzzyq::navigation_uniform_problem();
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(
      fuzzyq::GreedyPolicy(p, std::vector<double>(10)),
      Contains(
          "theta has 10 entries but problem 'navigation-uniform' needs 729 states x 9 actions"));
}

TEST_CASE("a warm start interpolates a coarse theta onto the fine centers", "[policy][warm]") {
  const auto fine = fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {9, 9, 5, 5});
  const auto coarse = fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {5, 5, 3, 3});
  // An affine function of the state per action is reproduced exactly on the fine centers.
  const auto affine = [](const std::vector<double>& x, std::size_t j) {
    return 1.0 + 0.5 * x[0] - 2.0 * x[1] + 0.25 * x[2] + x[3] + static_cast<double>(j);
  };
  std::vector<double> theta(coarse.partition.size() * 9);
  for (std::size_t i = 0; i < coarse.partition.size(); ++i)
    for (std::size_t j = 0; j < 9; ++j) theta[i * 9 + j] = affine(coarse.partition.center(i), j);
  const auto warm = fuzzyq::interpolate_theta(coarse, theta, fine);
  REQUIRE(warm.size() == fine.partition.size() * 9);
  for (std::size_t i = 0; i < fine.partition.size(); ++i)
    for (std::size_t j = 0; j < 9; ++j)
      REQUIRE(warm[i * 9 + j] == Approx(affine(fine.partition.center(i), j)).margin(1e-12));
  // Onto itself, theta comes back exactly: every center has degree 1 in its own set.
  CHECK(fuzzyq::interpolate_theta(coarse, theta, coarse) == theta);
  // Warm from the coarse solution, the fine solve reaches the same theta* in fewer sweeps.
  const fuzzyq::SolverOptions o{0.9, 1e-3, 100000, 2};
  const auto coarse_r = fuzzyq::solve(fuzzyq::compile_model(coarse), fuzzyq::Variant::parallel, o);
  const auto table = fuzzyq::compile_model(fine);
  const auto cold = fuzzyq::solve(table, fuzzyq::Variant::parallel, o);
  const auto hot = fuzzyq::solve(table, fuzzyq::Variant::parallel, o, {},
                                 fuzzyq::interpolate_theta(coarse, coarse_r.theta, fine));
  CHECK(hot.iterations < cold.iterations);
  CHECK(fuzzyq::test::max_abs_diff(hot.theta, cold.theta) <=
        hot.error_bound() + cold.error_bound());
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(fuzzyq::interpolate_theta(coarse, std::vector<double>(5), fine),
                    Contains("the warm start's theta has 5 entries"));
}

TEST_CASE(
    "a coarse grid's start is the coarse problem's own solve, under the certificate its "
    "variant allows",
    "[policy][warm]") {
  using fuzzyq::Certificate;
  using fuzzyq::Variant;
  const auto fine = fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {9, 9, 5, 5});
  const std::vector<std::size_t> counts = {5, 5, 3, 3};
  fuzzyq::SolverOptions o{0.9, 1e-3, 100000, 2};
  o.bound = 0.05;
  o.certificate = Certificate::span;
  o.serial_order = fuzzyq::SerialOrder::value;  // the index order from theta_0 = 0
  const auto table = fuzzyq::compile_model(fuzzyq::with_uniform_grid(fine, counts));
  // (the coarse variant asked for, the fine solve's) -> (the variant run, its certificate)
  struct Case {
    std::optional<Variant> asked;
    Variant fine, runs;
    Certificate certificate;
  };
  for (const Case& c :
       {Case{std::nullopt, Variant::parallel, Variant::parallel, Certificate::span},
        Case{std::nullopt, Variant::serial, Variant::serial, Certificate::contraction},
        Case{Variant::parallel, Variant::block_gs_self, Variant::parallel, Certificate::span},
        Case{Variant::serial_self, Variant::parallel, Variant::serial_self,
             Certificate::contraction}}) {
    const fuzzyq::CoarseStart s = fuzzyq::solve_coarse_grid(fine, {counts, c.asked}, c.fine, o);
    CHECK(s.variant == c.runs);
    CHECK(s.certificate == c.certificate);
    CHECK(s.rows == table.rows());
    CHECK(s.grid.partition.size() == 5 * 5 * 3 * 3);
    fuzzyq::SolverOptions expect = o;
    expect.certificate = c.certificate;
    expect.serial_order = fuzzyq::SerialOrder::c;
    const auto own = fuzzyq::solve(table, c.runs, expect);
    CHECK(s.iterations == own.iterations);
    CHECK(s.theta == own.theta);
    CHECK(s.seconds >= s.solve_seconds);
  }
  // A fine solve capped at 5 sweeps (to be resumed) starts where the uncapped one does.
  fuzzyq::SolverOptions capped = o;
  capped.max_iter = 5;
  CHECK(fuzzyq::solve_coarse_grid(fine, {counts, {}}, Variant::serial, capped).theta ==
        fuzzyq::solve_coarse_grid(fine, {counts, {}}, Variant::serial, o).theta);
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(fuzzyq::solve_coarse_grid(fine, {{11, 9, 5, 5}, {}}, Variant::parallel, o),
                    Contains("11 centers in dimension 0 are more than the problem's 9"));
  CHECK_THROWS_WITH(fuzzyq::solve_coarse_grid(fine, {{5, 5}, {}}, Variant::parallel, o),
                    Contains("2 counts for the problem's 4 state dimensions"));
  CHECK_THROWS_WITH(fuzzyq::solve_coarse_grid(fine, {{5, 1, 3, 3}, {}}, Variant::parallel, o),
                    Contains("grid count 1 for dimension 1 must be at least 2"));
}

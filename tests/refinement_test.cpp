// SPDX-License-Identifier: MIT
// The accuracy of fuzzy Q-iteration as the centres densify, where Q* is known (decay_model.hpp),
// and the refinement that chooses centres (fuzzyq/refinement.hpp).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "decay_model.hpp"
#include "fuzzyq/bellman_residual.hpp"
#include "fuzzyq/consistency_study.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/refinement.hpp"
#include "fuzzyq/refinement_study.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/warm_start.hpp"
#include "study_grids.hpp"

using Catch::Matchers::Contains;
using fuzzyq::test::decay_problem;
using fuzzyq::test::DecayModel;

namespace {

constexpr double kGamma = 0.9;

fuzzyq::SolverOptions tight() {
  fuzzyq::SolverOptions o;
  o.gamma = kGamma;
  o.bound = 1e-12;
  o.max_iter = 100000;
  o.threads = 2;
  return o;
}

std::vector<double> solved_theta(const fuzzyq::Problem& p) {
  auto r = fuzzyq::solve(fuzzyq::compile_model(p), fuzzyq::Variant::serial, tight());
  REQUIRE(r.converged());
  return r.theta;
}

// max |F(theta)(x, u) - Q*(x, u)| over 1001 points that are no centre.
double true_error(const fuzzyq::Problem& p, const std::vector<double>& theta) {
  const fuzzyq::Problem eval = fuzzyq::detail::evaluation_problem(p, 1001);
  const std::vector<double> q = fuzzyq::interpolate_theta(p, theta, eval);
  double e = 0.0;
  for (std::size_t i = 0; i < eval.partition.size(); ++i) {
    const double x = eval.partition.dim(0).center(i);
    for (std::size_t j = 0; j < 2; ++j)
      e = std::max(e, std::abs(q[i * 2 + j] - DecayModel::q_star(x, double(j), kGamma)));
  }
  return e;
}

}  // namespace

TEST_CASE("the Q error falls as h^2 where Q* is a parabola, within Proposition 4's bound",
          "[study]") {
  const double c = 1.0 / (1.0 - kGamma * DecayModel::a * DecayModel::a);
  std::vector<double> h, e;
  for (std::size_t n : {9, 17, 33, 65}) {
    const fuzzyq::Problem p = decay_problem(n);
    const double spacing = 2.0 / double(n - 1);
    const double err = true_error(p, solved_theta(p));
    const double epsilon = c * spacing * spacing / 4;  // Q*'s interpolation error, exactly
    CHECK(err <= 2 * epsilon / (1 - kGamma));
    CHECK(err > 0.0);
    h.push_back(spacing);
    e.push_back(err);
  }
  // A piecewise-linear interpolant of a smooth Q* is second order.
  CHECK(fuzzyq::log_log_slope(h, e) == Approx(2.0).margin(0.15));
}

TEST_CASE("the consistency study's reference error bounds the reference's true error", "[study]") {
  fuzzyq::ConsistencyOptions o;
  o.grids = {9, 17, 33};
  o.reference = 257;
  o.eval_points = 201;
  o.starts = 5;
  o.threads = 2;
  const fuzzyq::Problem p = decay_problem(5);
  const fuzzyq::ConsistencyStudy s = fuzzyq::study_consistency(p, tight(), o);
  // The reference's change against its half is its convergence check: with Q* known, it is at
  // least the reference's true error, and far below the errors it measures.
  const fuzzyq::Problem ref = decay_problem(o.reference);
  CHECK(s.reference_error >= true_error(ref, solved_theta(ref)));
  CHECK(s.reference_error < s.grids.back().q_error_max / 10);
  CHECK(s.rate_q_max == Approx(2.0).margin(0.2));
  // Each grid's study error is its true error, to the reference's.
  for (const auto& g : s.grids) {
    const fuzzyq::Problem grid = decay_problem(g.centers);
    CHECK(std::abs(g.q_error_max - true_error(grid, solved_theta(grid))) <=
          s.reference_error + 1e-3 * g.q_error_max);
  }
}

TEST_CASE("the Bellman residual vanishes at the centres of a solution and not between them",
          "[refine]") {
  const fuzzyq::Problem p = decay_problem(9);
  const std::vector<double> theta = solved_theta(p);
  const std::vector<double> at_centres = fuzzyq::bellman_residual(p, theta, p, kGamma, 2);
  for (double r : at_centres) CHECK(std::abs(r) < 1e-10);
  const fuzzyq::Problem mid{"midpoints", p.model,
                            fuzzyq::ProductPartition({fuzzyq::TriangularPartition(
                                {-0.875, -0.625, -0.375, -0.125, 0.125, 0.375, 0.625, 0.875})}),
                            p.actions};
  const std::vector<double> between = fuzzyq::bellman_residual(p, theta, mid, kGamma, 2);
  CHECK(*std::max_element(between.begin(), between.end()) > 1e-3);
  // The residual bound holds: ||Q* - F(theta)|| <= max |residual| / (1 - gamma) up to what the
  // midpoints miss of the sup, a factor well within 2 here.
  double largest = 0.0;
  for (double r : between) largest = std::max(largest, std::abs(r));
  CHECK(true_error(p, theta) <= 2 * largest / (1 - kGamma));
}

TEST_CASE("refinement only adds centres and its estimate falls to the target", "[refine]") {
  fuzzyq::RefineOptions o;
  o.start = {5};
  o.target = 1e-3;
  o.max_states = 1000;
  o.threads = 2;
  std::vector<std::vector<double>> grids;
  std::vector<double> estimates;
  const fuzzyq::Refinement r = fuzzyq::refine_centers(
      decay_problem(5), tight(), o,
      [&](const fuzzyq::RefineRound& round, const fuzzyq::Problem& p, std::span<const double>) {
        CHECK(round.states == p.partition.size());
        grids.push_back(p.partition.dim(0).centers());
        estimates.push_back(round.estimate);
      });
  INFO(r.stop);
  REQUIRE(r.reached);
  REQUIRE(grids.size() >= 3);
  CHECK(r.rounds.back().estimate <= o.target);
  for (std::size_t k = 1; k < grids.size(); ++k) {
    CHECK(grids[k].size() > grids[k - 1].size());
    for (double c : grids[k - 1])
      CHECK(std::find(grids[k].begin(), grids[k].end(), c) != grids[k].end());
    CHECK(estimates[k] < estimates[k - 1]);
  }
  // The estimate is an upper bound here: the true error is below it.
  CHECK(true_error(r.problem, r.theta) <= r.rounds.back().estimate);
}

TEST_CASE("refinement keeps within its budget of states and says why it stopped", "[refine]") {
  const auto def = fuzzyq::builtin_definition("dc-motor");
  fuzzyq::RefineOptions o;
  o.target = 1e-9;  // unreachable: the budget ends it
  o.max_states = 400;
  o.threads = 2;
  const fuzzyq::Refinement r = fuzzyq::refine_centers(def.problem, def.options, o);
  CHECK_FALSE(r.reached);
  CHECK_THAT(r.stop, Contains("budget of 400 states"));
  for (const auto& round : r.rounds) CHECK(round.states <= 400);
  CHECK(r.problem.partition.size() == r.rounds.back().states);
}

TEST_CASE("refinement refuses options it cannot honour, naming them", "[refine]") {
  const auto def = fuzzyq::builtin_definition("dc-motor");
  fuzzyq::RefineOptions o;
  o.target = 1.0;
  o.start = {2, 5};
  CHECK_THROWS_WITH(fuzzyq::refine_centers(def.problem, def.options, o), Contains("start: 2"));
  o.start = {5};
  CHECK_THROWS_WITH(fuzzyq::refine_centers(def.problem, def.options, o),
                    Contains("1 counts for a problem of 2"));
  o.start = {};
  o.target = 0.0;
  CHECK_THROWS_WITH(fuzzyq::refine_centers(def.problem, def.options, o), Contains("target = 0"));
  o.target = 1.0;
  o.mark = 1.5;
  CHECK_THROWS_WITH(fuzzyq::refine_centers(def.problem, def.options, o), Contains("mark = 1.5"));
  o.mark = 0.5;
  o.max_states = 10;
  CHECK_THROWS_WITH(fuzzyq::refine_centers(def.problem, def.options, o),
                    Contains("max_states = 10"));
}

TEST_CASE("the refinement study finds the smallest uniform grid as accurate", "[refine]") {
  fuzzyq::RefinementStudyOptions o;
  o.refine.start = {5};
  o.refine.target = 0.05;
  o.refine.threads = 2;
  o.reference = 257;
  o.eval_points = 201;
  const fuzzyq::RefinementStudy s = fuzzyq::study_refinement(decay_problem(5), tight(), o);
  REQUIRE(s.reached_target);
  REQUIRE(s.uniform_for_max.reached);
  REQUIRE(s.centers.size() == 1);
  CHECK(s.centers[0].size() == s.rounds.back().round.states);
  const auto& last = s.rounds.back();
  // The uniform grids are sorted, each solved from zero to the refinement's bound; the one named
  // reaches the refined max error and the one below it, if solved, does not.
  for (std::size_t k = 0; k < s.uniform.size(); ++k) {
    const auto& u = s.uniform[k];
    if (k > 0) CHECK(u.centers > s.uniform[k - 1].centers);
    if (u.states == s.uniform_for_max.states) CHECK(u.q_error_max <= last.q_error_max);
    if (u.states + 1 == s.uniform_for_max.states) CHECK(u.q_error_max > last.q_error_max);
  }
  // Each round's error against the reference is its true error, to the reference's own.
  const fuzzyq::Problem ref = decay_problem(o.reference);
  CHECK(s.reference_error >= true_error(ref, solved_theta(ref)));
  CHECK(last.q_error_max > s.reference_error);
}

// SPDX-License-Identifier: MIT
// The checks that recompute what a loaded answer claims (fuzzyq/verification.hpp), as properties
// of the theory: r / (1 + gamma) <= ||theta - theta*|| <= r / (1 - gamma) for the residual r of
// one sweep, for every variant's answer; an answer that claims less than that is refused.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/problems/registry.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/verification.hpp"
#include "random_problem.hpp"

using Catch::Matchers::Contains;
using fuzzyq::CompiledModel;
using fuzzyq::SolverOptions;
using fuzzyq::Variant;

namespace {

double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
  return d;
}

}  // namespace

TEST_CASE("the residual of one sweep brackets the distance to the fixed point", "[verify]") {
  std::mt19937_64 rng(36);
  for (int trial = 0; trial < 4; ++trial) {
    const CompiledModel table(fuzzyq::test::random_table(
        rng, {.states = 200, .actions = 4, .max_entries = 8, .terminal_fraction = 0.1}));
    const SolverOptions tight{0.9, 1e-13, 100000, 1};
    const auto star = fuzzyq::solve(table, Variant::parallel, tight).theta;
    for (Variant v : {Variant::parallel, Variant::serial, Variant::parallel_self,
                      Variant::serial_self, Variant::block_gs, Variant::block_gs_self}) {
      INFO(to_string(v) << " trial " << trial);
      const auto r = fuzzyq::solve(table, v, SolverOptions{0.9, 0.05, 1000, 2});
      const auto verdict = fuzzyq::verify_theta(table, r.theta, 0.9, r.error_bound(), "it");
      const double actual = distance(r.theta, star);
      CHECK(verdict.lower_bound <= actual + 1e-9);
      CHECK(actual <= verdict.certified_bound + 1e-9);
      CHECK(verdict.claimed_bound == r.error_bound());
      // Moved far from where it claims to be, the same theta is refused, naming the numbers.
      std::vector<double> moved = r.theta;
      moved[17] += 3.0 * (1.0 + 0.9) * r.error_bound() + 1.0;
      CHECK_THROWS_AS(fuzzyq::verify_theta(table, moved, 0.9, r.error_bound(), "moved"),
                      fuzzyq::InputError);
      // So is its record with another gamma.
      CHECK_THROWS_WITH(
          fuzzyq::verify_theta(table, r.theta, 0.5, r.error_bound(), "the record"),
          Contains("the record is not within its recorded bound") && Contains("gamma = 0.5"));
    }
  }
}

TEST_CASE("a resume that claims to be finished is checked before it is returned", "[verify]") {
  std::mt19937_64 rng(37);
  const CompiledModel table(fuzzyq::test::random_table(rng, {300, 4, 8}));
  const SolverOptions o{0.9, 1e-4, 100000, 1};
  const auto whole = fuzzyq::solve(table, Variant::parallel, o);
  REQUIRE(whole.converged());
  // The honest record returns as it was, without another sweep.
  const auto again = fuzzyq::solve(table, Variant::parallel, o, {}, fuzzyq::continue_from(whole));
  CHECK(again.theta == whole.theta);
  CHECK(again.iterations == whole.iterations);
  // Stopped early, with its last delta edited down to one that meets the stop rule: refused.
  const auto early = fuzzyq::solve(table, Variant::parallel, SolverOptions{0.9, 1e-4, 5, 1});
  REQUIRE(early.iterations == 5);
  fuzzyq::SolveStart edited = fuzzyq::continue_from(early);
  edited.deltas.back() = 1e-5;
  CHECK_THROWS_WITH(fuzzyq::solve(table, Variant::parallel, o, {}, edited),
                    Contains("claims to be finished after 5 sweeps is not within its recorded"));
}

TEST_CASE("a table's rows are checked against the model bitwise", "[verify]") {
  const fuzzyq::Problem p = fuzzyq::make_problem("navigation-uniform");
  for (fuzzyq::Layout layout :
       {fuzzyq::Layout::stencil, fuzzyq::Layout::csr, fuzzyq::Layout::csr_float}) {
    INFO(to_string(layout));
    fuzzyq::CompileOptions co;
    co.layout = layout;
    const CompiledModel table = fuzzyq::compile_model(p, co);
    const auto every = fuzzyq::verify_table(p, table, 0, 1);
    CHECK(every.rows_checked == table.rows());
    const auto some = fuzzyq::verify_table(p, table, 700, 2);
    CHECK(some.rows_checked >= 700);
    CHECK(some.rows_checked < table.rows());
  }
  // One reward changed: found when every row is checked, naming the row.
  const CompiledModel table = fuzzyq::compile_model(p);
  const auto& s = std::get<fuzzyq::StencilTable>(table.table());
  std::vector<double> reward = s.reward();
  reward[4321] += 0.125;
  const CompiledModel edited(
      fuzzyq::StencilTable(s.states(), s.actions(), s.strides(), s.base(), s.frac(), reward,
                           s.terminal(), s.wrap_strides(), s.wrap()),
      table.shape());
  CHECK_THROWS_WITH(fuzzyq::verify_table(p, edited, 0, 0),
                    Contains("row 4321 (state 480, action 1) is not the model's: its reward"));
  CHECK(fuzzyq::table_sample_rows(6561) == 6561);
  CHECK(fuzzyq::table_sample_rows(1000000) == 10000);
  CHECK(fuzzyq::table_sample_rows(50000) == 1000);
}

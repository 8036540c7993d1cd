// SPDX-License-Identifier: MIT
// The span (McQueen-Porteus) certificate: theta* lies in [theta_k + f min d, theta_k + f max d],
// f = gamma / (1 - gamma), d = theta_k - theta_k-1, for the paper's Jacobi mapping (it commutes
// with adding a constant where no row is terminal, and is one-sided where some are).
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <random>
#include <vector>

#include "fuzzyq/checkpoint_files.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/solution_files.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "random_problem.hpp"

using Catch::Matchers::Contains;
using fuzzyq::Certificate;
using fuzzyq::SolverOptions;
using fuzzyq::Variant;

namespace {

SolverOptions span_options(double gamma, double bound) {
  SolverOptions o{gamma, 1e-300, 100000, 2};
  o.bound = bound;
  o.certificate = Certificate::span;
  return o;
}

// theta_k itself: the same sweeps, stopped by max_iter, without the span's shift.
std::vector<double> iterate(const fuzzyq::CompiledModel& m, double gamma, int sweeps) {
  return fuzzyq::solve(m, Variant::parallel, {gamma, 1e-300, sweeps, 2}).theta;
}

}  // namespace

TEST_CASE("the span certificate's interval holds theta*, and its midpoint is within the bound",
          "[solver][span]") {
  std::mt19937_64 rng(31);
  for (double terminal : {0.0, 0.2}) {
    for (double min_reward : {0.0, -5.0}) {
      const auto table = fuzzyq::CompiledModel(
          fuzzyq::test::random_table(rng, {150, 4, 8, 10.0, min_reward, terminal}));
      for (double gamma : {0.9, 0.99}) {
        const double f = gamma / (1.0 - gamma);
        const auto star = fuzzyq::solve(table, Variant::parallel, {gamma, 1e-13, 100000, 2});
        REQUIRE(star.converged());
        for (double bound : {1.0, 0.01}) {
          INFO("terminal " << terminal << ", min reward " << min_reward << ", gamma " << gamma
                           << ", bound " << bound);
          const auto r = fuzzyq::solve(table, Variant::parallel, span_options(gamma, bound));
          REQUIRE(r.converged());
          CHECK(r.terminal_rows == (terminal > 0.0));
          CHECK(r.error_bound() <= bound);
          CHECK(r.span.change_low <= r.span.change_high);
          // The theorem itself, row by row, on theta_k (the iterate before the shift).
          const auto theta_k = iterate(table, gamma, r.iterations);
          double low = r.span.change_low, high = r.span.change_high;
          if (r.terminal_rows) low = std::min(low, 0.0), high = std::max(high, 0.0);
          for (std::size_t i = 0; i < theta_k.size(); ++i) {
            const double gap = star.theta[i] - theta_k[i];
            CHECK(gap >= f * low - 1e-9);
            CHECK(gap <= f * high + 1e-9);
            // theta is theta_k moved by one constant, the interval's midpoint.
            CHECK(r.theta[i] - theta_k[i] == Approx(r.span.shift).margin(1e-9));
          }
          CHECK(fuzzyq::test::max_abs_diff(r.theta, star.theta) <= r.error_bound() + 1e-9);
          // Never more sweeps than the contraction bound, whose certificate is never the tighter.
          SolverOptions contraction = span_options(gamma, bound);
          contraction.certificate = Certificate::contraction;
          const auto c = fuzzyq::solve(table, Variant::parallel, contraction);
          CHECK(r.iterations <= c.iterations);
        }
      }
    }
  }
}

TEST_CASE("the paper's problem certifies 0.49 in 201 sweeps under the span bound, not 343",
          "[solver][span]") {
  const auto model = fuzzyq::compile_model(fuzzyq::navigation_uniform_problem());
  const auto span = fuzzyq::solve(model, Variant::parallel, span_options(0.98, 0.49));
  CHECK(span.iterations == 201);
  CHECK(span.error_bound() <= 0.49);
  CHECK_FALSE(span.terminal_rows);
  SolverOptions contraction = span_options(0.98, 0.49);
  contraction.certificate = Certificate::contraction;
  CHECK(fuzzyq::solve(model, Variant::parallel, contraction).iterations == 343);
  const auto star = fuzzyq::solve(model, Variant::parallel, {0.98, 1e-9, 100000, 2});
  REQUIRE(star.converged());
  CHECK(fuzzyq::test::max_abs_diff(span.theta, star.theta) <= span.error_bound());
}

TEST_CASE("the span certificate is refused where it does not hold", "[solver][span]") {
  std::mt19937_64 rng(32);
  const auto table = fuzzyq::CompiledModel(fuzzyq::test::random_table(rng, {40, 3, 4}));
  for (Variant v : {Variant::serial, Variant::parallel_self, Variant::serial_self,
                    Variant::block_gs, Variant::block_gs_self}) {
    INFO(to_string(v));
    CHECK_THROWS_WITH(fuzzyq::solve(table, v, span_options(0.9, 0.1)),
                      Contains("parallel variant only") && Contains(std::string(to_string(v))));
  }
  SolverOptions no_bound;
  no_bound.certificate = Certificate::span;
  CHECK_THROWS_WITH(fuzzyq::validate(no_bound), Contains("give bound > 0"));
  CHECK(fuzzyq::parse_certificate("span") == Certificate::span);
  CHECK(fuzzyq::parse_certificate("contraction") == Certificate::contraction);
  CHECK_THROWS_WITH(fuzzyq::parse_certificate("tight"), Contains("unknown certificate 'tight'"));
}

TEST_CASE("a span solve stopped and resumed ends bitwise where the uninterrupted one ends",
          "[solver][span][resume]") {
  std::mt19937_64 rng(33);
  const auto table = fuzzyq::CompiledModel(fuzzyq::test::random_table(rng, {300, 4, 8}));
  const SolverOptions o = span_options(0.95, 0.01);
  const auto whole = fuzzyq::solve(table, Variant::parallel, o);
  REQUIRE(whole.converged());
  REQUIRE(whole.iterations > 20);
  REQUIRE(whole.span.shift != 0.0);
  const auto stopped = fuzzyq::solve(table, Variant::parallel, o, [&](const auto& r) {
    return r.iteration < 17 ? fuzzyq::ObserverAction::proceed : fuzzyq::ObserverAction::stop;
  });
  REQUIRE(stopped.iterations == 17);
  CHECK_FALSE(fuzzyq::continue_from(stopped).span.has_value());
  const auto resumed =
      fuzzyq::solve(table, Variant::parallel, o, {}, fuzzyq::continue_from(stopped));
  CHECK(resumed.theta == whole.theta);
  CHECK(resumed.deltas == whole.deltas);
  CHECK(resumed.span.shift == whole.span.shift);
  // A finished span solve resumed returns as it was: no sweep, no second shift.
  const auto again = fuzzyq::solve(table, Variant::parallel, o, {}, fuzzyq::continue_from(whole));
  CHECK(again.converged());
  CHECK(again.iterations == whole.iterations);
  CHECK(again.theta == whole.theta);
  CHECK(again.span.shift == whole.span.shift);
  CHECK(again.error_bound() == whole.error_bound());
  // Asked for a tighter bound, it sweeps on from the midpoint and certifies that.
  const auto tighter =
      fuzzyq::solve(table, Variant::parallel, span_options(0.95, 0.001), {}, continue_from(whole));
  CHECK(tighter.iterations > whole.iterations);
  CHECK(tighter.error_bound() <= 0.001);
}

TEST_CASE("a span solve's record survives solution and checkpoint files", "[io][span]") {
  namespace fs = std::filesystem;
  const auto p = fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {5, 5, 3, 3});
  const auto model = fuzzyq::compile_model(p);
  const SolverOptions o = span_options(0.98, 0.49);
  const auto r = fuzzyq::solve(model, Variant::parallel, o);
  REQUIRE(r.converged());
  const fs::path dir = fs::temp_directory_path() / "fuzzyq-span-test";
  fs::remove_all(dir);
  fuzzyq::save_solution(dir / "solution", p, {r}, "", "{}");
  const auto loaded = fuzzyq::load_solution(dir / "solution", p, "parallel").result();
  CHECK(loaded.options.certificate == Certificate::span);
  CHECK(loaded.span.change_low == r.span.change_low);
  CHECK(loaded.span.change_high == r.span.change_high);
  CHECK(loaded.span.shift == r.span.shift);
  CHECK(loaded.error_bound() == r.error_bound());

  fuzzyq::write_checkpoint(dir / "checkpoint", p, o,
                           {{Variant::parallel, 1, fuzzyq::continue_from(r)}});
  const auto entries = fuzzyq::read_checkpoint(dir / "checkpoint", p, o);
  REQUIRE(entries.size() == 1);
  REQUIRE(entries[0].start.span.has_value());
  CHECK(entries[0].start.span->shift == r.span.shift);
  const auto resumed = fuzzyq::solve(model, Variant::parallel, o, {}, entries[0].start);
  CHECK(resumed.theta == r.theta);
  CHECK(resumed.iterations == r.iterations);
  // A checkpoint of the same solve under the contraction certificate is not this one's.
  SolverOptions contraction = o;
  contraction.certificate = Certificate::contraction;
  CHECK_THROWS_WITH(fuzzyq::read_checkpoint(dir / "checkpoint", p, contraction),
                    Contains("certificate"));
  fs::remove_all(dir);
}

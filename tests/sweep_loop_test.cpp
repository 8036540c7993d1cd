// SPDX-License-Identifier: MIT
// The iteration loop both solvers run (fuzzyq/sweep_loop.hpp), over synthetic sweeps whose
// changes are known in advance, so that every stop, resume and failure rule is checked exactly.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/sweep_loop.hpp"
#include "fuzzyq/theta_checksum.hpp"

namespace {

using fuzzyq::SolveResult;
using fuzzyq::SolveStart;
using fuzzyq::StopReason;
using fuzzyq::SweepLoop;

// A contraction's changes: sweep k (from 1) changes theta by gamma^(k-1).
struct Geometric {
  double gamma = 0.9;
  int calls = 0;
  int done = 0;  // sweeps before this run (a resume continues the sequence)
  double operator()() { return std::pow(gamma, done + calls++); }
};

SolveResult result_with(const fuzzyq::SolverOptions& o) {
  SolveResult r;
  r.variant = fuzzyq::Variant::parallel;
  r.options = o;
  r.actions = 2;
  return r;
}

SolveResult run(const fuzzyq::SolverOptions& o, Geometric& g, const SolveStart& start = {},
                const fuzzyq::IterationObserver& observer = {},
                std::function<bool(bool)> agree = {}) {
  SolveResult r = result_with(o);
  SweepLoop loop;
  loop.sweep = [&] { return g(); };
  loop.theta = [] { return std::vector<double>(4, 0.0); };
  loop.agree_stop = std::move(agree);
  fuzzyq::run_sweep_loop(r, start, observer, loop, std::chrono::steady_clock::now());
  return r;
}

}  // namespace

TEST_CASE("the loop stops at the first change the stop rule accepts", "[solver][loop]") {
  fuzzyq::SolverOptions o;
  o.delta = 1e-3;
  Geometric g;
  const SolveResult r = run(o, g);
  // 0.9^(k-1) <= 1e-3 first at k - 1 = ceil(log(1e-3) / log(0.9)) = 66.
  REQUIRE(r.iterations == 67);
  REQUIRE(g.calls == 67);
  REQUIRE(r.stop_reason == StopReason::converged);
  REQUIRE(r.deltas.size() == 67);
  REQUIRE(r.deltas.back() <= 1e-3);
  REQUIRE(r.deltas[65] > 1e-3);
  // The certified bound instead: gamma_o d / (1 - gamma_o) <= bound.
  o.bound = 0.05;
  Geometric h;
  const SolveResult b = run(o, h);
  REQUIRE(b.stop_reason == StopReason::converged);
  REQUIRE(b.error_bound() <= 0.05);
  REQUIRE(o.gamma * b.deltas[b.deltas.size() - 2] / (1 - o.gamma) > 0.05);
}

TEST_CASE("a resumed loop ends where the uninterrupted one does", "[solver][loop]") {
  fuzzyq::SolverOptions o;
  o.delta = 1e-4;
  Geometric whole;
  const SolveResult full = run(o, whole);
  for (int cut : {1, 2, 17, full.iterations - 1}) {
    fuzzyq::SolverOptions capped = o;
    capped.max_iter = cut;
    Geometric first;
    const SolveResult a = run(capped, first);
    REQUIRE(a.stop_reason == StopReason::max_iterations);
    REQUIRE(a.iterations == cut);
    Geometric rest;
    rest.done = cut;
    const SolveResult b = run(o, rest, SolveStart{std::vector<double>(4, 1.0), cut, a.deltas});
    REQUIRE(b.iterations == full.iterations);
    REQUIRE(b.deltas == full.deltas);
    REQUIRE(rest.calls == full.iterations - cut);
  }
  // A start that already met the stop rule sweeps no more.
  Geometric none;
  const SolveResult again =
      run(o, none, SolveStart{std::vector<double>(4, 1.0), full.iterations, full.deltas});
  REQUIRE(none.calls == 0);
  REQUIRE(again.stop_reason == StopReason::converged);
  REQUIRE(again.deltas == full.deltas);
}

TEST_CASE("an observer's stop, and a stop agreed from elsewhere, end the loop", "[solver][loop]") {
  fuzzyq::SolverOptions o;
  o.delta = 1e-6;
  Geometric g;
  int seen = 0;
  const SolveResult r = run(o, g, {}, [&](const fuzzyq::IterationReport& rep) {
    ++seen;
    REQUIRE(rep.iteration == seen);
    REQUIRE(rep.theta().size() == 4);
    return rep.iteration == 5 ? fuzzyq::ObserverAction::stop : fuzzyq::ObserverAction::proceed;
  });
  REQUIRE(r.iterations == 5);
  REQUIRE(r.stop_reason == StopReason::stopped_by_observer);
  // This process's observer proceeds; another's asks to stop after sweep 3 (a signal on
  // another rank): the agreement stops this one too, after the same sweep.
  Geometric h;
  int asked = 0;
  const SolveResult s = run(
      o, h, {}, [](const fuzzyq::IterationReport&) { return fuzzyq::ObserverAction::proceed; },
      [&](bool mine) {
        REQUIRE_FALSE(mine);
        return ++asked == 3;
      });
  REQUIRE(asked == 3);
  REQUIRE(s.iterations == 3);
  REQUIRE(s.stop_reason == StopReason::stopped_by_observer);
}

TEST_CASE("a change that is not finite fails the solve with the sweep named", "[solver][loop]") {
  fuzzyq::SolverOptions o;
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    SolveResult r = result_with(o);
    int calls = 0;
    SweepLoop loop;
    loop.sweep = [&] { return ++calls % 4 == 0 ? bad : 1.0; };  // each run: sweep 4
    REQUIRE_THROWS_AS(fuzzyq::run_sweep_loop(r, {}, {}, loop, std::chrono::steady_clock::now()),
                      fuzzyq::NumericalFailure);
    REQUIRE_THROWS_WITH(fuzzyq::run_sweep_loop(r, {}, {}, loop, std::chrono::steady_clock::now()),
                        Catch::Matchers::Contains("parallel sweep 4"));
  }
  SolveResult r = result_with(o);
  const std::vector<double> theta = {1.0, 2.0, 3.0, std::numeric_limits<double>::quiet_NaN()};
  REQUIRE_THROWS_AS(fuzzyq::check_finite_theta(r, theta, 10), fuzzyq::NumericalFailure);
  REQUIRE_THROWS_WITH(fuzzyq::check_finite_theta(r, theta, 10),
                      Catch::Matchers::Contains("theta entry (11, 1) is nan"));
}

TEST_CASE("a start is checked before any sweep", "[solver][loop]") {
  REQUIRE_NOTHROW(fuzzyq::check_start(SolveStart{}, 6));
  REQUIRE_THROWS_AS(fuzzyq::check_start(SolveStart{{}, 2, {1.0, 0.5}}, 6), std::invalid_argument);
  REQUIRE_THROWS_AS(fuzzyq::check_start(SolveStart{std::vector<double>(6), 2, {1.0}}, 6),
                    std::invalid_argument);
  REQUIRE_THROWS_AS(fuzzyq::check_start(SolveStart{std::vector<double>(5), 0, {}}, 6),
                    std::invalid_argument);
  std::vector<double> inf(6, 0.0);
  inf[3] = std::numeric_limits<double>::infinity();
  REQUIRE_THROWS_AS(fuzzyq::check_start(SolveStart{inf, 0, {}}, 6), std::invalid_argument);
  REQUIRE_THROWS_WITH(fuzzyq::check_start(SolveStart{inf, 0, {}}, 6),
                      Catch::Matchers::Contains("theta_0 entry 3 is inf"));
}

TEST_CASE("a theta checksum continued over blocks is the whole one's", "[io][loop]") {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> d;
  std::vector<double> theta(1000);
  for (double& x : theta) x = d(rng);
  const std::uint64_t whole = fuzzyq::theta_checksum(theta);
  std::uniform_int_distribution<std::size_t> cut(0, theta.size());
  for (int trial = 0; trial < 50; ++trial) {
    std::size_t a = cut(rng), b = cut(rng);
    if (a > b) std::swap(a, b);
    const std::span<const double> t(theta);
    std::uint64_t h = fuzzyq::theta_checksum(t.first(a));
    h = fuzzyq::theta_checksum(t.subspan(a, b - a), h);
    h = fuzzyq::theta_checksum(t.subspan(b), h);
    REQUIRE(h == whole);
  }
  // Any changed bit changes it, and so does the order of the blocks.
  std::vector<double> edited = theta;
  edited[500] = std::nextafter(edited[500], 1e300);
  REQUIRE(fuzzyq::theta_checksum(edited) != whole);
  const std::span<const double> t(theta);
  REQUIRE(fuzzyq::theta_checksum(t.first(500), fuzzyq::theta_checksum(t.subspan(500))) != whole);
  REQUIRE(fuzzyq::theta_checksum_hex(whole).size() == 16);
}

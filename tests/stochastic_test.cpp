// SPDX-License-Identifier: MIT
// Stochastic models (the paper's footnote 4): the disturbances' quadrature nodes, the expected
// sweeps against their reference twins bitwise, the expected backup as a monotone
// gamma-contraction, problem files with [[noise]] sections and their refusals, and the solves of a
// shipped stochastic problem. The fixed point against an independent implementation is the SciPy
// test (tests/stochastic/scipy_expectation.py).
#include <tbb/task_arena.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "batched_model.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/evaluation.hpp"
#include "fuzzyq/kernels/cell_table.hpp"
#include "fuzzyq/kernels/expected_stencil_view.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"
#include "fuzzyq/memory.hpp"
#include "fuzzyq/noise.hpp"
#include "fuzzyq/policy.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/problems/registry.hpp"
#include "fuzzyq/simulation.hpp"
#include "fuzzyq/solve_plan.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/stochastic_table.hpp"
#include "fuzzyq/table_files.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "random_problem.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using fuzzyq::kernels::RowRule;

namespace {

const fs::path kProblems = FUZZYQ_PROBLEMS_DIR;
const fs::path kData = fs::path(FUZZYQ_TESTS_DIR) / "data";

// A random stochastic table: `samples` random stencil sub-rows a row and random probabilities.
fuzzyq::StochasticTable random_stochastic(std::mt19937_64& rng, std::size_t dims,
                                          std::size_t actions, std::size_t samples, bool periodic) {
  auto sub =
      fuzzyq::test::random_stencil(rng, dims, actions * samples, 0.1, dims <= 3 ? 5 : 3, periodic);
  std::vector<double> p = fuzzyq::test::random_vector(rng, samples, 0.1, 1.0);
  double total = 0.0;
  for (double v : p) total += v;
  for (double& v : p) v /= total;
  return fuzzyq::StochasticTable(actions, std::move(sub), std::move(p));
}

double mean_of_power(const fuzzyq::NoiseNodes& n, int power) {
  double m = 0.0;
  for (std::size_t s = 0; s < n.count(); ++s) m += n.probability[s] * std::pow(n.w[s], power);
  return m;
}

// The scale of the terms of mean_of_power, against which its rounding is measured.
double abs_moment(const fuzzyq::NoiseNodes& n, int power) {
  double m = 0.0;
  for (std::size_t s = 0; s < n.count(); ++s)
    m += n.probability[s] * std::abs(std::pow(n.w[s], power));
  return m;
}

fuzzyq::Noise normal(double mean, double std, int samples) {
  fuzzyq::Noise n;
  n.name = "w";
  n.distribution = fuzzyq::NoiseDistribution::normal;
  n.mean = mean;
  n.std = std;
  n.samples = samples;
  return n;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// noisy-map.toml with `from` replaced by `to` (once).
std::string edited_map(const std::string& from, const std::string& to) {
  std::string text = read_text(kData / "noisy-map.toml");
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("quadrature nodes integrate the moments of their distribution exactly",
          "[stochastic][noise]") {
  // Gauss-Hermite: E[w^k] of N(0, 1) is (k - 1)!! for even k, 0 for odd, exact to degree 2n - 1.
  for (int n = 1; n <= 12; ++n) {
    INFO("normal, " << n << " nodes");
    const auto nodes = fuzzyq::noise_nodes({normal(0.0, 1.0, n)});
    REQUIRE(nodes.count() == static_cast<std::size_t>(n));
    double double_factorial = 1.0;
    for (int k = 0; k <= 2 * n - 1; ++k) {
      if (k >= 2 && k % 2 == 0) double_factorial *= k - 1;
      const double want = k % 2 == 1 ? 0.0 : double_factorial;
      CHECK(std::abs(mean_of_power(nodes, k) - want) <= 1e-12 * abs_moment(nodes, k));
    }
    // Symmetric about the mean, probabilities positive and summing to 1.
    for (std::size_t s = 0; s < nodes.count(); ++s) {
      CHECK(nodes.w[s] == -nodes.w[nodes.count() - 1 - s]);
      CHECK(nodes.probability[s] > 0.0);
    }
    CHECK(std::abs(mean_of_power(nodes, 0) - 1.0) <= 1e-15);
  }
  // Gauss-Legendre: E[w^k] of U(-1, 1) is 1 / (k + 1) for even k.
  for (int n = 1; n <= 12; ++n) {
    INFO("uniform, " << n << " nodes");
    fuzzyq::Noise u;
    u.name = "w";
    u.distribution = fuzzyq::NoiseDistribution::uniform;
    u.low = -1.0;
    u.high = 1.0;
    u.samples = n;
    const auto nodes = fuzzyq::noise_nodes({u});
    for (int k = 0; k <= 2 * n - 1; ++k) {
      const double want = k % 2 == 1 ? 0.0 : 1.0 / (k + 1);
      CHECK(std::abs(mean_of_power(nodes, k) - want) <= 1e-13 * abs_moment(nodes, k));
    }
  }
  // Scaled: N(2, 0.5^2) has mean 2 and variance 0.25.
  const auto scaled = fuzzyq::noise_nodes({normal(2.0, 0.5, 4)});
  CHECK(std::abs(mean_of_power(scaled, 1) - 2.0) <= 1e-14);
  CHECK(std::abs(mean_of_power(scaled, 2) - 4.25) <= 1e-13);
}

TEST_CASE("the product rule of several disturbances, and the single-node cases",
          "[stochastic][noise]") {
  fuzzyq::Noise d;
  d.name = "d";
  d.distribution = fuzzyq::NoiseDistribution::discrete;
  d.values = {-1.0, 0.0, 2.0};
  d.probabilities = {0.25, 0.0, 0.75};
  const auto nodes = fuzzyq::noise_nodes({normal(0.0, 1.0, 3), d});
  // A value of probability 0 is left out: 3 x 2 nodes, the first disturbance slowest.
  REQUIRE(nodes.count() == 6);
  REQUIRE(nodes.dims == 2);
  const auto alone = fuzzyq::noise_nodes({normal(0.0, 1.0, 3)});
  for (std::size_t a = 0; a < 3; ++a) {
    for (std::size_t b = 0; b < 2; ++b) {
      const std::size_t s = a * 2 + b;
      CHECK(nodes.w[s * 2] == alone.w[a]);
      CHECK(nodes.w[s * 2 + 1] == (b == 0 ? -1.0 : 2.0));
      CHECK(nodes.probability[s] == alone.probability[a] * (b == 0 ? 0.25 : 0.75));
    }
  }
  // No spread: one node of probability 1, the deterministic model at the mean.
  for (const auto& n : {normal(0.3, 0.0, 5)}) {
    const auto one = fuzzyq::noise_nodes({n, n});
    REQUIRE(one.count() == 1);
    CHECK(one.w == std::vector<double>{0.3, 0.3});
    CHECK(one.probability == std::vector<double>{1.0});
  }
  CHECK(fuzzyq::noise_nodes({}).count() == 0);
}

TEST_CASE("a disturbance's bad parameters are refused, naming it and the value",
          "[stochastic][noise]") {
  CHECK_THROWS_WITH(fuzzyq::validate(normal(0.0, -0.1, 3)), Contains("'w'") && Contains("-0.1"));
  CHECK_THROWS_WITH(fuzzyq::validate(normal(0.0, 0.1, 0)), Contains("samples = 0"));
  CHECK_THROWS_WITH(fuzzyq::validate(normal(0.0, 0.1, 65)), Contains("samples = 65"));
  fuzzyq::Noise d;
  d.name = "d";
  d.distribution = fuzzyq::NoiseDistribution::discrete;
  d.values = {1.0, 2.0};
  d.probabilities = {0.5, 0.5 + 2e-12};
  CHECK_THROWS_WITH(fuzzyq::validate(d), Contains("not 1 within"));
  d.probabilities = {1.5, -0.5};
  CHECK_THROWS_WITH(fuzzyq::validate(d), Contains("probabilities[1] = -0.5"));
  d.probabilities = {1.0};
  CHECK_THROWS_WITH(fuzzyq::validate(d), Contains("2 values and 1 probabilities"));
}

TEST_CASE("every expected sweep equals its reference twin bitwise", "[stochastic][kernel]") {
  std::mt19937_64 rng(391);
  const double gamma = 0.93;
  for (std::size_t dims : {1, 2, 3, 4, 6}) {
    for (std::size_t actions : {1, 2, 3, 5, 9}) {
      for (std::size_t samples : {2, 5}) {
        const bool periodic = (dims + actions) % 2 == 0;
        INFO("dims " << dims << ", actions " << actions << ", samples " << samples);
        const auto table = random_stochastic(rng, dims, actions, samples, periodic);
        const auto view = table.view();
        REQUIRE(view.rows() == table.rows());
        const auto theta = fuzzyq::test::random_vector(rng, table.rows(), -20, 20);
        std::vector<double> want(theta.size());
        const double want_change =
            fuzzyq::kernels::jacobi_sweep_reference(view, actions, gamma, theta, want);
        for (int threads : {1, 2, 4}) {
          std::vector<double> got(theta.size());
          const double change = tbb::task_arena(threads).execute(
              [&] { return fuzzyq::kernels::jacobi_sweep(view, actions, gamma, theta, got); });
          REQUIRE(got == want);
          REQUIRE(change == want_change);
        }
        // Each node's cell form, its sweep added into the expectation alike.
        const auto cells = fuzzyq::kernels::build_cell_table(view, actions);
        REQUIRE(cells.samples() == samples);
        REQUIRE(cells.rows() == table.rows());
        for (int threads : {1, 2}) {
          std::vector<double> got(theta.size());
          const double change = tbb::task_arena(threads).execute(
              [&] { return fuzzyq::kernels::jacobi_sweep(cells, gamma, theta, got); });
          REQUIRE(got == want);
          REQUIRE(change == want_change);
        }
        auto a = theta, b = theta;
        const double ca = fuzzyq::kernels::gauss_seidel_sweep(view, actions, gamma, a);
        REQUIRE(ca == fuzzyq::kernels::gauss_seidel_sweep_reference(view, actions, gamma, b));
        REQUIRE(a == b);
        for (std::size_t blocks : {1, 2, 3}) {
          if (blocks > table.states()) break;
          std::vector<double> x(theta.size()), y(theta.size());
          const double cx = tbb::task_arena(2).execute([&] {
            return fuzzyq::kernels::block_gauss_seidel_sweep(view, actions, gamma, theta, x,
                                                             blocks);
          });
          REQUIRE(cx == fuzzyq::kernels::block_gauss_seidel_sweep_reference(view, actions, gamma,
                                                                            theta, y, blocks));
          REQUIRE(x == y);
        }
      }
    }
  }
  // The reference is the formula: row r is sum_s p_s times the deterministic backup of sub-row
  // s R + r, and one node of probability 1 is the deterministic sweep itself.
  const auto one = fuzzyq::test::random_stencil(rng, 2, 3, 0.1, 5, false);
  const std::vector<double> certain{1.0};
  const fuzzyq::kernels::ExpectedStencilView as_expected{one.view(), certain};
  const auto theta = fuzzyq::test::random_vector(rng, one.rows(), -5, 5);
  std::vector<double> det(theta.size()), exp(theta.size());
  fuzzyq::kernels::jacobi_sweep_reference(one.view(), 3, gamma, theta, det);
  fuzzyq::kernels::jacobi_sweep(as_expected, 3, gamma, theta, exp);
  CHECK(det == exp);
  // The self rule is refused, with the reason.
  std::vector<double> out(theta.size());
  CHECK_THROWS_WITH(fuzzyq::kernels::jacobi_sweep(as_expected, 3, gamma, theta, out, RowRule::self),
                    Contains("self rule is not defined for a stochastic table"));
  const auto cells = fuzzyq::kernels::build_cell_table(as_expected, 3);
  CHECK_THROWS_WITH(fuzzyq::kernels::jacobi_sweep(cells, gamma, theta, out, RowRule::self),
                    Contains("self rule is not defined for a stochastic table"));
  fuzzyq::kernels::jacobi_sweep(cells, gamma, theta, out);
  CHECK(out == det);
}

TEST_CASE("the expected Jacobi sweep in split9 and cells is the reference's, bitwise",
          "[stochastic][kernel]") {
  // 9 actions, 3 and 4 dimensions: each node's table through the split9 body (a lean copy has
  // none, and its solves keep row-major theta).
  const bool built = fuzzyq::kernels::split9_sweeps_built();
  std::mt19937_64 rng(393);
  for (std::size_t dims : {3, 4}) {
    for (std::size_t samples : {2, 3}) {
      INFO("dims " << dims << ", samples " << samples);
      const auto table = random_stochastic(rng, dims, 9, samples, false);
      const auto view = table.view();
      REQUIRE(
          fuzzyq::kernels::preferred_theta_layout(view.sub, 9) ==
          (built ? fuzzyq::kernels::ThetaLayout::split9 : fuzzyq::kernels::ThetaLayout::row_major));
      const auto theta = fuzzyq::test::random_vector(rng, table.rows(), -20, 20);
      std::vector<double> want(theta.size());
      const double want_change =
          fuzzyq::kernels::jacobi_sweep_reference(view, 9, 0.93, theta, want);
      std::vector<double> split(theta.size()), next(theta.size()), back(theta.size());
      fuzzyq::kernels::to_theta_layout(fuzzyq::kernels::ThetaLayout::split9, 9, theta, split);
      for (int threads : {1, 2}) {
        if (!built) break;
        const double change = tbb::task_arena(threads).execute([&] {
          return fuzzyq::kernels::jacobi_sweep(view, 9, 0.93, split, next,
                                               fuzzyq::kernels::ThetaLayout::split9);
        });
        fuzzyq::kernels::from_theta_layout(fuzzyq::kernels::ThetaLayout::split9, 9, next, back);
        REQUIRE(back == want);
        REQUIRE(change == want_change);
      }
      // The solver's every body for it (planned as for a deterministic table of its shape, or
      // asked for): the same bits.
      const fuzzyq::CompiledModel model(table);
      fuzzyq::SolverOptions o{0.9, 1e-6, 200};
      const auto planned = fuzzyq::solve(model, fuzzyq::Variant::parallel, o);
      CHECK(planned.plan.decided_by != "only");
      for (const auto order :
           {fuzzyq::SweepOrder::rows, fuzzyq::SweepOrder::split9, fuzzyq::SweepOrder::cells}) {
        if (order == fuzzyq::SweepOrder::split9 && !built) continue;
        o.sweep_order = order;
        const auto asked = fuzzyq::solve(model, fuzzyq::Variant::parallel, o);
        INFO("sweep order " << fuzzyq::to_string(order));
        CHECK(asked.plan.body == fuzzyq::to_string(order));
        CHECK(asked.theta == planned.theta);
        CHECK(asked.iterations == planned.iterations);
      }
    }
  }
}

TEST_CASE("the expected backup is a monotone gamma-contraction", "[stochastic][theory]") {
  // A convex combination of gamma-contractions that are monotone is both (docs/DESIGN.md,
  // stochastic models): checked on random tables and random pairs of theta.
  std::mt19937_64 rng(392);
  const double gamma = 0.9;
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t actions = 1 + trial % 4, samples = 2 + trial % 3;
    const auto table = random_stochastic(rng, 1 + trial % 3, actions, samples, trial % 2 == 1);
    const auto view = table.view();
    const auto a = fuzzyq::test::random_vector(rng, table.rows(), -10, 10);
    auto b = a;
    // b >= a, by a random non-negative amount per entry.
    for (double& x : b) x += std::uniform_real_distribution<double>(0.0, 3.0)(rng);
    std::vector<double> ta(a.size()), tb(b.size());
    fuzzyq::kernels::jacobi_sweep_reference(view, actions, gamma, a, ta);
    fuzzyq::kernels::jacobi_sweep_reference(view, actions, gamma, b, tb);
    for (std::size_t r = 0; r < a.size(); ++r) REQUIRE(ta[r] <= tb[r] + 1e-12);
    CHECK(fuzzyq::test::max_abs_diff(ta, tb) <=
          gamma * fuzzyq::test::max_abs_diff(a, b) * (1.0 + 1e-12));
  }
}

TEST_CASE("a stochastic problem file: solved, pinned, serial never slower than parallel",
          "[stochastic][problem-file]") {
  const auto def = fuzzyq::load_problem_file(kProblems / "dc-motor-load.toml");
  REQUIRE(def.problem.model->noise().size() == 1);
  const auto model = fuzzyq::compile_model(def.problem);
  REQUIRE(model.samples() == 5);
  REQUIRE(model.rows() == 41 * 41 * 5);
  // A sub-row costs a deterministic row's bytes; the probabilities are shared.
  const auto& table = std::get<fuzzyq::StochasticTable>(model.table());
  CHECK(table.bytes() == table.sub_rows().bytes() + 5 * sizeof(double));
  // The memory estimate covers what a cell-order Jacobi solve holds: the table, a cell table per
  // node, the iterate, its spare, the result and the expectation's scratch.
  {
    fuzzyq::SolverOptions cells = def.options;
    cells.sweep_order = fuzzyq::SweepOrder::cells;
    const auto need = fuzzyq::solve_memory_need(def.problem, fuzzyq::Layout::stencil,
                                                {fuzzyq::Variant::parallel}, cells);
    const auto built = fuzzyq::kernels::build_cell_table(table.view(), 5);
    CHECK(need.bytes >= table.bytes() + built.bytes() + 4 * model.rows() * sizeof(double));
    CHECK_THAT(need.detail, Contains("cell-order tables"));
  }
  const auto par = fuzzyq::solve(model, fuzzyq::Variant::parallel, def.options);
  const auto ser = fuzzyq::solve(model, fuzzyq::Variant::serial, def.options);
  const auto blk = fuzzyq::solve(model, fuzzyq::Variant::block_gs, def.options);
  CHECK(par.iterations == 63);
  CHECK(ser.iterations == 54);
  CHECK(ser.iterations <= par.iterations);
  CHECK(blk.iterations <= par.iterations);
  // One fixed point, within the bounds.
  CHECK(fuzzyq::test::max_abs_diff(ser.theta, par.theta) <= ser.error_bound() + par.error_bound());
  CHECK(fuzzyq::test::max_abs_diff(blk.theta, par.theta) <= blk.error_bound() + par.error_bound());
  // The self variants are refused with the reason.
  CHECK_THROWS_WITH(fuzzyq::solve(model, fuzzyq::Variant::serial_self, def.options),
                    Contains("not defined for a stochastic model"));
  // A bound with no variant named: the planner takes block-gs, not the self rule.
  fuzzyq::SolverOptions o = def.options;
  o.bound = 0.5;
  const auto plan = fuzzyq::plan_solve(def.problem, o, {});
  REQUIRE(plan.variants == std::vector<fuzzyq::Variant>{fuzzyq::Variant::block_gs});
}

TEST_CASE("a disturbance of no spread gives the deterministic table and theta, bitwise",
          "[stochastic][problem-file]") {
  // std = 0 against the same file with the disturbance a constant at the mean.
  const auto noisy = fuzzyq::parse_problem_file(
      edited_map("distribution = \"discrete\"\nvalues = [-0.2, 0.3]\nprobabilities = [0.6, 0.4]",
                 "distribution = \"normal\"\nmean = 0.1\nstd = 0\nsamples = 5"),
      "std0.toml");
  auto fixed_text = edited_map(
      "[[noise]]\nname = \"push\"\ndistribution = \"discrete\"\nvalues = [-0.2, 0.3]\n"
      "probabilities = [0.6, 0.4]",
      "");
  fixed_text.replace(fixed_text.find("[model]\n"), 8, "[model]\nconstants = { push = 0.1 }\n");
  const auto fixed = fuzzyq::parse_problem_file(fixed_text, "fixed.toml");
  const auto a = fuzzyq::compile_model(noisy.problem);
  const auto b = fuzzyq::compile_model(fixed.problem);
  REQUIRE(a.samples() == 1);
  const auto& ta = std::get<fuzzyq::StencilTable>(a.table());
  const auto& tb = std::get<fuzzyq::StencilTable>(b.table());
  CHECK(ta.base() == tb.base());
  CHECK(ta.frac() == tb.frac());
  CHECK(ta.reward() == tb.reward());
  CHECK(ta.terminal() == tb.terminal());
  for (auto v : {fuzzyq::Variant::parallel, fuzzyq::Variant::serial}) {
    CHECK(fuzzyq::solve(a, v, noisy.options).theta == fuzzyq::solve(b, v, fixed.options).theta);
  }
}

TEST_CASE("[[noise]] sections: bad input names the file, line, key and value",
          "[stochastic][problem-file]") {
  const auto refused = [](const std::string& text) {
    try {
      (void)fuzzyq::parse_problem_file(text, "noisy.toml");
    } catch (const fuzzyq::InputError& e) {
      return std::string(e.what());
    }
    FAIL("accepted");
    return std::string();
  };
  const std::string probs = "probabilities = [0.6, 0.4]";
  CHECK_THAT(refused(edited_map(probs, "probabilities = [1.2, -0.2]")),
             Contains("noisy.toml', line") && Contains("noise[0].probabilities[1]") &&
                 Contains("-0.2 is negative"));
  CHECK_THAT(refused(edited_map(probs, "probabilities = [0.6, 0.3]")),
             Contains("noise[0]") && Contains("sum to 0.8999") && Contains("not 1 within"));
  const std::string discrete = "distribution = \"discrete\"\nvalues = [-0.2, 0.3]\n" + probs;
  CHECK_THAT(refused(edited_map(discrete,
                                "distribution = \"normal\"\nmean = 0\nstd = -1\n"
                                "samples = 3")),
             Contains("noise[0].std") && Contains("-1 is negative"));
  CHECK_THAT(
      refused(edited_map(discrete, "distribution = \"normal\"\nmean = 0\nstd = 1\nsamples = 65")),
      Contains("noise[0].samples") && Contains("65"));
  CHECK_THAT(
      refused(edited_map(discrete, "distribution = \"normal\"\nmean = 0\nstd = 1\nsamples = 0")),
      Contains("noise[0].samples") && Contains("0 is below"));
  CHECK_THAT(refused(edited_map("distribution = \"discrete\"", "distribution = \"poisson\"")),
             Contains("noise[0].distribution") && Contains("'poisson' is not one of"));
  CHECK_THAT(refused(edited_map("name = \"push\"", "name = \"v\"")),
             Contains("noise[0].name") && Contains("'v' is already the name"));
  CHECK_THAT(refused(edited_map(probs, probs + "\nsamples = 3")),
             Contains("noise[0].samples") && Contains("unknown key"));
  // A disturbance the expressions do not know is an unknown name there.
  CHECK_THAT(refused(edited_map("+ push", "+ gust")), Contains("'gust'"));
}

TEST_CASE("a stochastic problem round-trips through its resolved file and its saved table",
          "[stochastic][problem-file]") {
  const auto def = fuzzyq::load_problem_file(kData / "noisy-map.toml");
  const auto again = fuzzyq::parse_problem_file(fuzzyq::to_problem_file(def), "resolved.toml");
  REQUIRE(again.problem.model->noise().size() == 1);
  CHECK(again.problem.model->definition() == def.problem.model->definition());
  const auto model = fuzzyq::compile_model(def.problem);
  REQUIRE(model.samples() == 2);
  const fs::path dir = fs::temp_directory_path() / "fuzzyq-stochastic-table";
  fs::remove_all(dir);
  fuzzyq::write_table(dir, def.problem, model);
  const auto back = fuzzyq::read_table(dir, def.problem);
  REQUIRE(back.samples() == 2);
  const auto& a = std::get<fuzzyq::StochasticTable>(model.table());
  const auto& b = std::get<fuzzyq::StochasticTable>(back.table());
  CHECK(a.probability() == b.probability());
  CHECK(a.sub_rows().base() == b.sub_rows().base());
  CHECK(a.sub_rows().frac() == b.sub_rows().frac());
  CHECK(fuzzyq::solve(model, fuzzyq::Variant::serial, def.options).theta ==
        fuzzyq::solve(back, fuzzyq::Variant::serial, def.options).theta);
  // The table is checked against its model, sub-row by sub-row: the same file read for a model
  // whose disturbance has moved is refused.
  const auto moved = fuzzyq::parse_problem_file(
      fuzzyq::to_problem_file(def).replace(fuzzyq::to_problem_file(def).find("-0.2"), 4, "-0.25"),
      "moved.toml");
  CHECK_THROWS_AS(fuzzyq::read_table(dir, moved.problem), fuzzyq::InputError);
  fs::remove_all(dir);
}

TEST_CASE("a stochastic model's runs draw from the distribution: the same seed, the same numbers",
          "[stochastic][evaluation]") {
  const auto def = fuzzyq::load_problem_file(kProblems / "dc-motor-load.toml");
  const auto theta =
      fuzzyq::solve(fuzzyq::compile_model(def.problem), fuzzyq::Variant::serial, def.options).theta;
  const fuzzyq::InterpolatedPolicy policy(def.problem, theta);
  const std::vector<std::vector<double>> starts{{1.0, 0.0}, {-2.0, 10.0}};
  fuzzyq::EvaluationOptions o{def.options.gamma, 0.1, 1, 8, 11};
  const auto one = fuzzyq::evaluate_policy(*def.problem.model, policy, starts, o);
  o.threads = 2;
  const auto two = fuzzyq::evaluate_policy(*def.problem.model, policy, starts, o);
  // In lockstep (a model of expensive calls): each run's draws are its own, the same numbers.
  const fuzzyq::testing::BatchedModel batched(def.problem.model, 100);
  const auto lockstep = fuzzyq::evaluate_policy(batched, policy, starts, o);
  REQUIRE(one.runs == 8);
  for (std::size_t s = 0; s < starts.size(); ++s) {
    CHECK(two.starts[s].discounted_return == one.starts[s].discounted_return);
    CHECK(lockstep.starts[s].discounted_return == one.starts[s].discounted_return);
    CHECK(one.starts[s].runs == 8);
    CHECK(one.starts[s].return_standard_error > 0.0);
  }
  CHECK(one.mean_return_standard_error > 0.0);
  // The runs are simulate's with their own seeds; another seed gives other runs.
  double mean0 = 0.0;
  for (std::size_t k = 0; k < 8; ++k) {
    mean0 += fuzzyq::simulate(*def.problem.model, policy, starts[0], one.horizon, o.gamma, {},
                              fuzzyq::run_seed(11, k))
                 .discounted_return;
  }
  CHECK(std::abs(mean0 / 8 - one.starts[0].discounted_return) <= 1e-12 * std::abs(mean0));
  o.seed = 12;
  CHECK(fuzzyq::evaluate_policy(*def.problem.model, policy, starts, o).mean_return !=
        one.mean_return);
  // The draws are the distribution's, not the nodes': a run's disturbances spread continuously.
  std::mt19937_64 random(5);
  const auto noise = def.problem.model->noise();
  const auto nodes = fuzzyq::noise_nodes(noise);
  double w = 0.0;
  fuzzyq::draw_disturbances(noise, random, std::span<double>(&w, 1));
  CHECK(std::find(nodes.w.begin(), nodes.w.end(), w) == nodes.w.end());
  // A deterministic model runs once a start whatever is asked.
  const auto det = fuzzyq::builtin_definition("dc-motor");
  const fuzzyq::InterpolatedPolicy det_policy(
      det.problem,
      fuzzyq::solve(fuzzyq::compile_model(det.problem), fuzzyq::Variant::serial, det.options)
          .theta);
  const auto once = fuzzyq::evaluate_policy(*det.problem.model, det_policy, starts, o);
  CHECK(once.runs == 1);
  CHECK(once.mean_return_standard_error == 0.0);
}

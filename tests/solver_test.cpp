// SPDX-License-Identifier: MIT
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <random>
#include <string>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/solve_option_table.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "random_problem.hpp"

using Catch::Matchers::Contains;
using fuzzyq::SolverOptions;
using fuzzyq::Variant;

TEST_CASE("options out of range are refused with their value", "[solver]") {
  CHECK_THROWS_WITH(fuzzyq::validate(SolverOptions{1.0, 0.01, 10, 0}),
                    Contains("gamma = 1 is outside [0, 1)"));
  CHECK_THROWS_WITH(fuzzyq::validate(SolverOptions{-0.1, 0.01, 10, 0}), Contains("gamma = -0.1"));
  CHECK_THROWS_WITH(fuzzyq::validate(SolverOptions{0.9, 0.0, 10, 0}), Contains("delta = 0"));
  CHECK_THROWS_WITH(fuzzyq::validate(SolverOptions{0.9, 0.1, 0, 0}), Contains("max_iter = 0"));
  CHECK_THROWS_WITH(fuzzyq::validate(SolverOptions{0.9, 0.1, 10, -2}), Contains("threads = -2"));
  CHECK_THROWS_WITH(fuzzyq::parse_variant("jacobi"), Contains("unknown variant 'jacobi'"));
}

TEST_CASE("the solve stops at max_iter or when the observer asks", "[solver]") {
  std::mt19937_64 rng(8);
  const auto t = fuzzyq::test::random_table(rng, {});
  const auto capped = fuzzyq::solve(t, Variant::parallel, {0.99, 1e-12, 7, 1});
  CHECK(capped.iterations == 7);
  CHECK(capped.stop_reason == fuzzyq::StopReason::max_iterations);
  CHECK(capped.deltas.size() == 7);

  int seen = 0;
  const auto stopped = fuzzyq::solve(
      t, Variant::serial, {0.99, 1e-12, 1000, 1}, [&](const fuzzyq::IterationReport& r) {
        ++seen;
        CHECK(r.iteration == seen);
        return r.iteration == 5 ? fuzzyq::ObserverAction::stop : fuzzyq::ObserverAction::proceed;
      });
  CHECK(stopped.iterations == 5);
  CHECK(seen == 5);
  CHECK(stopped.stop_reason == fuzzyq::StopReason::stopped_by_observer);
}

TEST_CASE("deltas are the sup-norm distance of successive iterates", "[solver]") {
  std::mt19937_64 rng(10);
  const auto t = fuzzyq::test::random_table(rng, {});
  for (auto v : {Variant::parallel, Variant::serial}) {
    std::vector<double> prev(t.rows(), 0.0);
    for (int k = 1; k <= 5; ++k) {
      const auto r = fuzzyq::solve(t, v, {0.9, 1e-15, k, 1});
      CHECK(r.deltas.back() == fuzzyq::test::max_abs_diff(r.theta, prev));
      prev = r.theta;
    }
  }
}

TEST_CASE("the serial variant's MATLAB order visits the first dimension fastest",
          "[solver][order]") {
  const auto v = fuzzyq::serial_visit(fuzzyq::SerialOrder::matlab, {{2, 3}, {3, 2}});
  // States (i, j) are 3 i + j; MATLAB's linear index runs i fastest.
  CHECK(v.states == std::vector<std::int32_t>{0, 3, 1, 4, 2, 5});
  CHECK(v.actions == std::vector<std::int32_t>{0, 2, 4, 1, 3, 5});
  CHECK(fuzzyq::serial_visit(fuzzyq::SerialOrder::c, {{2, 3}, {3}}).states.empty());
  CHECK(fuzzyq::parse_serial_order("matlab") == fuzzyq::SerialOrder::matlab);
  CHECK_THROWS_WITH(fuzzyq::parse_serial_order("fortran"),
                    Contains("unknown serial order 'fortran'"));
  // A bare CSR table knows no grid, so it refuses the MATLAB order instead of guessing.
  std::mt19937_64 rng(9);
  const auto t = fuzzyq::test::random_table(rng, {});
  SolverOptions o;
  o.serial_order = fuzzyq::SerialOrder::matlab;
  CHECK_THROWS_WITH(fuzzyq::solve(t, Variant::serial, o), Contains("needs the grid's shape"));
}

TEST_CASE("a solve starts from any theta_0, and from theta* stops at once", "[solver][warm]") {
  std::mt19937_64 rng(11);
  const auto t = fuzzyq::test::random_table(rng, {});
  const SolverOptions o{0.9, 1e-12, 100000, 1};
  const auto star = fuzzyq::solve(t, Variant::parallel, o);
  for (Variant v :
       {Variant::parallel, Variant::serial, Variant::parallel_self, Variant::serial_self}) {
    // theta* to 1e-12 moves by less than 1e-9 in a sweep.
    const auto again = fuzzyq::solve(t, v, {0.9, 1e-9, 100000, 1}, {}, star.theta);
    CHECK(again.iterations == 1);
    CHECK(again.final_delta() <= 1e-10);
    CHECK(fuzzyq::test::max_abs_diff(again.theta, star.theta) <= 1e-11);
  }
  // From anywhere else: the same fixed point.
  const auto start = fuzzyq::test::random_vector(rng, t.rows(), -50, 50);
  CHECK(fuzzyq::test::max_abs_diff(fuzzyq::solve(t, Variant::serial, o, {}, start).theta,
                                   star.theta) <= 1e-9);
  CHECK_THROWS_WITH(fuzzyq::solve(t, Variant::parallel, o, {}, std::vector<double>(3)),
                    Contains("theta_0 has 3 entries"));
  auto bad = star.theta;
  bad[7] = NAN;
  CHECK_THROWS_WITH(fuzzyq::solve(t, Variant::parallel, o, {}, bad),
                    Contains("theta_0 entry 7 is nan"));
}

TEST_CASE("the bound stop ends at the first sweep whose certified error meets it",
          "[solver][bound]") {
  std::mt19937_64 rng(12);
  const auto t = fuzzyq::test::random_table(rng, {});
  for (double bound : {1.0, 0.1, 1e-4}) {
    SolverOptions o{0.95, 1e-300, 100000, 1};
    o.bound = bound;
    for (Variant v : {Variant::parallel, Variant::serial_self}) {
      const auto r = fuzzyq::solve(t, v, o);
      REQUIRE(r.converged());
      CHECK(r.error_bound() <= bound);
      const double before = 0.95 * r.deltas[r.deltas.size() - 2] / 0.05;
      CHECK(before > bound);
      // And the bound holds against theta*.
      const auto star = fuzzyq::solve(t, Variant::parallel, {0.95, 1e-12, 100000, 1});
      CHECK(fuzzyq::test::max_abs_diff(r.theta, star.theta) <= r.error_bound() + 1e-9);
    }
  }
  SolverOptions bad;
  bad.bound = -1;
  CHECK_THROWS_WITH(fuzzyq::validate(bad), Contains("bound = -1 must be a finite number >= 0"));
}

TEST_CASE("variants solved side by side give what each gives alone", "[solver][side-by-side]") {
  std::mt19937_64 rng(13);
  const auto table = fuzzyq::CompiledModel(fuzzyq::test::random_table(rng, {200, 4, 8}));
  const std::vector<Variant> variants = {Variant::parallel,      Variant::serial,
                                         Variant::parallel_self, Variant::serial_self,
                                         Variant::block_gs,      Variant::block_gs_self};
  std::atomic<int> reports{0};
  const auto together = fuzzyq::solve_all(table, variants, {0.9, 1e-6, 100000, 4},
                                          [&](const fuzzyq::IterationReport&) {
                                            ++reports;
                                            return fuzzyq::ObserverAction::proceed;
                                          });
  REQUIRE(together.size() == variants.size());
  int sweeps = 0;
  for (std::size_t k = 0; k < variants.size(); ++k) {
    INFO(to_string(variants[k]));
    CHECK(together[k].variant == variants[k]);
    // Block Gauss-Seidel ran alone on all 4 threads, as 4 blocks; the others shared them.
    const auto alone = fuzzyq::solve(table, variants[k], {0.9, 1e-6, 100000, 4});
    CHECK(together[k].theta == alone.theta);
    CHECK(together[k].iterations == alone.iterations);
    if (fuzzyq::is_serial(variants[k])) CHECK(together[k].threads == 1);
    if (fuzzyq::is_block(variants[k])) CHECK(together[k].blocks == 4);
    sweeps += together[k].iterations;
  }
  CHECK(reports == sweeps);  // every sweep of every variant reported, none lost to a race
}

TEST_CASE("a solve whose theta stops being finite fails, never converges", "[solver][numerics]") {
  // One state, one action, a self-loop rewarded with 1e308: theta overflows in the second sweep.
  const fuzzyq::TransitionTable huge(1, 1, {0, 1}, {0}, {1.0}, {1e308}, {0});
  for (Variant v :
       {Variant::parallel, Variant::serial, Variant::parallel_self, Variant::block_gs}) {
    INFO(to_string(v));
    CHECK_THROWS_AS(fuzzyq::solve(huge, v, {0.9, 0.01, 100, 1}), fuzzyq::NumericalFailure);
  }
  CHECK_THROWS_WITH(fuzzyq::solve(huge, Variant::parallel, {0.9, 0.01, 100, 1}),
                    Contains("parallel sweep 2") && Contains("is inf"));
}

TEST_CASE("a solve stopped and resumed ends bitwise where the uninterrupted one ends",
          "[solver][resume]") {
  std::mt19937_64 rng(14);
  const auto table = fuzzyq::CompiledModel(fuzzyq::test::random_table(rng, {300, 4, 8}));
  for (Variant v : {Variant::parallel, Variant::serial, Variant::parallel_self,
                    Variant::serial_self, Variant::block_gs, Variant::block_gs_self}) {
    INFO(to_string(v));
    const SolverOptions o{0.9, 1e-6, 100000, 2};
    const auto whole = fuzzyq::solve(table, v, o);
    REQUIRE(whole.iterations > 20);
    // Stopped by an observer at sweep 17 (as a signal does), the theta it saw saved.
    std::vector<double> seen;
    const auto stopped = fuzzyq::solve(table, v, o, [&](const fuzzyq::IterationReport& r) {
      if (r.iteration < 17) return fuzzyq::ObserverAction::proceed;
      seen = r.theta();
      return fuzzyq::ObserverAction::stop;
    });
    CHECK(stopped.stop_reason == fuzzyq::StopReason::stopped_by_observer);
    CHECK(stopped.iterations == 17);
    CHECK(seen == stopped.theta);
    const auto resumed = fuzzyq::solve(table, v, o, {}, fuzzyq::continue_from(stopped));
    CHECK(resumed.theta == whole.theta);
    CHECK(resumed.deltas == whole.deltas);
    CHECK(resumed.iterations == whole.iterations);
    CHECK(resumed.stop_reason == fuzzyq::StopReason::converged);
    // Resuming a finished solve returns it as it was, without another sweep.
    const auto again = fuzzyq::solve(table, v, o, {}, fuzzyq::continue_from(whole));
    CHECK(again.theta == whole.theta);
    CHECK(again.iterations == whole.iterations);
    CHECK(again.converged());
  }
  CHECK_THROWS_WITH(fuzzyq::solve(table, Variant::parallel, {}, {},
                                  fuzzyq::SolveStart{std::vector<double>(table.rows()), 3, {}}),
                    Contains("one delta per sweep done"));
}

TEST_CASE("a table whose sweep is above max_sweep_terms is refused before it runs",
          "[solver][validation]") {
  const auto p = fuzzyq::navigation_uniform_problem();
  const auto model = fuzzyq::compile_model(p);  // 6,561 rows x 16 corners x 9 actions
  fuzzyq::SolverOptions o;
  o.max_sweep_terms = 6561.0 * 16 * 9 - 1;
  CHECK_THROWS_AS(fuzzyq::solve(model, fuzzyq::Variant::parallel, o), fuzzyq::ResourceError);
  CHECK_THROWS_WITH(fuzzyq::solve(model, fuzzyq::Variant::parallel, o),
                    Catch::Matchers::Contains("(6561 rows x 16 corners x 9 actions)"));
  o.max_sweep_terms = 6561.0 * 16 * 9;
  CHECK(fuzzyq::solve(model, fuzzyq::Variant::parallel, o).iterations == 343);
  o.max_sweep_terms = 0.0;  // no limit
  CHECK(fuzzyq::solve(model, fuzzyq::Variant::parallel, o).iterations == 343);
  o.max_sweep_terms = -1.0;
  CHECK_THROWS_WITH(fuzzyq::solve(model, fuzzyq::Variant::parallel, o),
                    Catch::Matchers::Contains("max_sweep_terms = -1 must be"));
}

TEST_CASE("a stop request abandons a sweep, and the iterate stays the last whole sweep's",
          "[solver][stop]") {
  // 25 states and 1,000 actions: a sweep of 1e8 corner x action terms, longer than the
  // 10 ms between the stop request's polls, on a table of only 25,000 rows.
  std::string values;
  for (int i = 0; i < 1000; ++i) values += (i ? ", " : "") + std::to_string(i * 1e-4);
  const auto def = fuzzyq::parse_problem_file(R"toml(
[model]
kind = "map"
sample_time = 1
next = ["x + 0.001*u", "v"]
reward = "-x*x"
max_abs_reward = 1
[[state]]
name = "x"
bounds = [-1, 1]
linspace = 5
[[state]]
name = "v"
bounds = [-1, 1]
linspace = 5
[[action]]
name = "u"
values = [)toml" + values + "]\n",
                                              "many-actions.toml");
  const fuzzyq::CompiledModel table = fuzzyq::compile_model(def.problem);
  fuzzyq::SolverOptions o;
  o.max_iter = 3;
  o.threads = 2;
  for (fuzzyq::Variant v :
       {fuzzyq::Variant::parallel, fuzzyq::Variant::block_gs, fuzzyq::Variant::serial}) {
    const auto whole = fuzzyq::solve(table, v, o, {}, fuzzyq::SolveStart{});
    // The loop's question before the first sweep is answered no, every later one yes: the stop
    // arrives during the first sweep.
    std::atomic<int> asked{0};
    const fuzzyq::StopRequest stop = [&] { return asked++ > 0; };
    const auto stopped = fuzzyq::solve(table, v, o, {}, fuzzyq::SolveStart{}, stop);
    CHECK(stopped.stop_reason == fuzzyq::StopReason::stopped_by_observer);
    REQUIRE(stopped.iterations <= 1);
    // The serial sweep asks before each slice of its states, the first one too.
    if (fuzzyq::is_serial(v)) CHECK(stopped.iterations == 0);
    if (stopped.iterations == 0) {  // abandoned: theta is still theta_0, the in-place one too
      CHECK(std::all_of(stopped.theta.begin(), stopped.theta.end(),
                        [](double x) { return x == 0.0; }));
    }
    // Wherever it stopped, the resume ends bitwise where the uninterrupted solve does.
    const auto resumed = fuzzyq::solve(table, v, o, {}, fuzzyq::continue_from(stopped));
    CHECK(resumed.iterations == whole.iterations);
    CHECK(resumed.deltas == whole.deltas);
    CHECK(resumed.theta == whole.theta);
  }
  // Asked before the first sweep, it begins none.
  const auto none = fuzzyq::solve(table, fuzzyq::Variant::parallel, o, {}, fuzzyq::SolveStart{},
                                  [] { return true; });
  CHECK(none.iterations == 0);
  CHECK(none.stop_reason == fuzzyq::StopReason::stopped_by_observer);
}

TEST_CASE("a serial sweep in slices, as under a stop request, is the whole sweep bitwise",
          "[solver][stop]") {
  const auto def = fuzzyq::builtin_definition("dc-motor");
  fuzzyq::SolverOptions o = def.options;
  o.max_iter = 40;
  const fuzzyq::Problem p = fuzzyq::with_uniform_grid(def.problem, {301, 301});
  for (fuzzyq::Layout layout : {fuzzyq::Layout::stencil, fuzzyq::Layout::csr}) {
    fuzzyq::CompileOptions c;
    c.layout = layout;
    const fuzzyq::CompiledModel table = fuzzyq::compile_model(p, c);
    for (fuzzyq::SerialOrder order : {fuzzyq::SerialOrder::c, fuzzyq::SerialOrder::matlab}) {
      o.serial_order = order;
      const auto whole = fuzzyq::solve(table, fuzzyq::Variant::serial, o);
      std::atomic<int> asked{0};
      const auto sliced =
          fuzzyq::solve(table, fuzzyq::Variant::serial, o, {}, fuzzyq::SolveStart{}, [&] {
            ++asked;
            return false;
          });
      // 453,005 rows, a few ms a sweep: the first sweep (of unknown length) runs in slices from
      // 4096 rows on, the later ones whole. The loop asks once per sweep besides.
      CHECK(asked.load() > o.max_iter + 2);
      CHECK(sliced.iterations == whole.iterations);
      CHECK(sliced.deltas == whole.deltas);
      CHECK(sliced.theta == whole.theta);
    }
  }
}

TEST_CASE("a variant is a sweep and a row rule, named once in the variants' table", "[solver]") {
  using fuzzyq::kernels::RowRule;
  // Every pair of a sweep and a rule is one variant, and back.
  for (fuzzyq::Sweep sweep :
       {fuzzyq::Sweep::jacobi, fuzzyq::Sweep::gauss_seidel, fuzzyq::Sweep::block_gauss_seidel}) {
    for (RowRule rule : {RowRule::paper, RowRule::self}) {
      const fuzzyq::Variant v = fuzzyq::variant_of(sweep, rule);
      CHECK(fuzzyq::sweep_of(v) == sweep);
      CHECK(fuzzyq::rule_of(v) == rule);
    }
  }
  // Each name parses back to its variant; "all" is the table in order; the option's help and
  // the parser's message name every variant.
  const auto all = fuzzyq::parse_variants("all");
  REQUIRE(all.size() == fuzzyq::kVariants.size());
  const std::string help = fuzzyq::option_help(fuzzyq::solve_option("variant"));
  std::string message;
  try {
    (void)fuzzyq::parse_variant("jacobi");
  } catch (const std::invalid_argument& e) {
    message = e.what();
  }
  for (std::size_t k = 0; k < all.size(); ++k) {
    const auto& spec = fuzzyq::kVariants[k];
    INFO(spec.name);
    CHECK(all[k] == spec.variant);
    CHECK(fuzzyq::parse_variant(spec.name) == spec.variant);
    CHECK(fuzzyq::to_string(spec.variant) == spec.name);
    CHECK(help.find(spec.name) != std::string_view::npos);
    CHECK(message.find(spec.name) != std::string::npos);
  }
  CHECK(fuzzyq::variants_text(all) ==
        "parallel,serial,parallel-self,serial-self,block-gs,"
        "block-gs-self");
  CHECK(fuzzyq::parse_variants("both") ==
        std::vector<fuzzyq::Variant>{fuzzyq::Variant::parallel, fuzzyq::Variant::serial});
}

namespace {
// Every value of a named table prints as its name and parses back; its option's help names each
// with its meaning, and a bad name's message lists them all.
template <class E, std::size_t N, class Parse>
void check_named(const std::array<fuzzyq::NamedValue<E>, N>& table, std::string_view keyword,
                 const Parse& parse) {
  const std::string help = fuzzyq::option_help(fuzzyq::solve_option(keyword));
  std::string message;
  try {
    (void)parse("no-such-name");
  } catch (const std::invalid_argument& e) {
    message = e.what();
  }
  CHECK_THAT(message, Catch::Matchers::Contains("'no-such-name'"));
  for (const auto& v : table) {
    INFO(keyword << ": " << v.name);
    CHECK(fuzzyq::to_string(v.value) == v.name);
    CHECK(parse(v.name) == v.value);
    CHECK(help.find(std::string(v.name) + " (" + std::string(v.help) + ")") != std::string::npos);
    CHECK(message.find(v.name) != std::string::npos);
  }
}
}  // namespace

TEST_CASE("each choice's names are written once, and --help and Python read them",
          "[solver][options]") {
  check_named(fuzzyq::kSweepOrders, "sweep_order", fuzzyq::parse_sweep_order);
  check_named(fuzzyq::kSerialOrders, "serial_order", fuzzyq::parse_serial_order);
  check_named(fuzzyq::kPlanModes, "plan", fuzzyq::parse_plan_mode);
  check_named(fuzzyq::kCertificates, "certificate", fuzzyq::parse_certificate);
  check_named(fuzzyq::kLayouts, "layout", fuzzyq::parse_layout);
  // No placeholder is left in any help text.
  for (const auto& o : fuzzyq::kSolveOptions) {
    INFO(o.keyword);
    CHECK(fuzzyq::option_help(o).find('{') == std::string::npos);
  }
}

// SPDX-License-Identifier: MIT
// The solve plan (fuzzyq/solve_plan.hpp): what it decides for each request, that the paper's
// experiment stays as the paper ran it, and that every route it plans for a bound ends within its
// certified bound of the fixed point.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/problems/registry.hpp"
#include "fuzzyq/solve_plan.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/warm_start.hpp"

using fuzzyq::Certificate;
using fuzzyq::SerialOrder;
using fuzzyq::SolvePlan;
using fuzzyq::SolveRequest;
using fuzzyq::SolverOptions;
using fuzzyq::Variant;

namespace {

SolverOptions bound_options(double bound) {
  SolverOptions o;
  o.bound = bound;
  return o;
}

// The plan executed as the command line executes it: the coarse grid solved and interpolated when
// the plan has one, then each variant from there.
std::vector<fuzzyq::SolveResult> run(const fuzzyq::Problem& problem, const SolvePlan& plan) {
  const fuzzyq::CompiledModel table = fuzzyq::compile_model(problem);
  std::vector<fuzzyq::SolveStart> starts;
  for (Variant v : plan.variants) {
    fuzzyq::SolveStart start;
    if (!plan.warm_grid.empty()) {
      const fuzzyq::CoarseStart c =
          fuzzyq::solve_coarse_grid(problem, {plan.warm_grid, plan.warm_variant}, v, plan.options);
      start.theta = fuzzyq::interpolate_theta(c.grid, c.theta, problem);
    }
    starts.push_back(std::move(start));
  }
  return fuzzyq::solve_all(table, plan.variants, plan.options, {}, starts);
}

double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

TEST_CASE("the coarse grid keeps about half the centers, and an odd count's middle one", "[plan]") {
  for (std::size_t n = 1; n <= 3; ++n) CHECK(fuzzyq::coarse_count(n) == n);
  for (std::size_t n = 4; n <= 301; ++n) {
    INFO("n = " << n);
    const std::size_t c = fuzzyq::coarse_count(n);
    CHECK(c >= 2);
    CHECK(c < n);
    CHECK(std::abs(static_cast<double>(c) - static_cast<double>(n) / 2.0) <= 1.0);
    if (n % 2 == 1) CHECK(c % 2 == 1);
  }
  CHECK(fuzzyq::coarse_count(41) == 21);
  CHECK(fuzzyq::coarse_count(31) == 15);
  CHECK(fuzzyq::coarse_count(21) == 11);
  CHECK(fuzzyq::coarse_count(16) == 8);
}

TEST_CASE("a stop on delta, or named variants, run as named", "[plan]") {
  const auto paper = fuzzyq::make_problem("navigation-uniform");
  SECTION("the paper's experiment: no variant, a delta: parallel and serial, contraction") {
    const SolvePlan p = fuzzyq::plan_solve(paper, SolverOptions{}, {});
    CHECK(p.decided_by == "request");
    CHECK(p.variants == std::vector<Variant>{Variant::parallel, Variant::serial});
    CHECK(p.options.certificate == Certificate::contraction);
    CHECK(p.options.serial_order == SerialOrder::c);
    CHECK(p.warm_grid.empty());
    const auto r = fuzzyq::solve_all(fuzzyq::compile_model(paper), p.variants, p.options);
    CHECK(r[0].iterations == 343);
    CHECK(r[1].iterations == 339);
  }
  SECTION("named variants with a bound keep the named certificate and no warm start") {
    SolveRequest q;
    q.variants = {Variant::serial};
    const SolvePlan p = fuzzyq::plan_solve(paper, bound_options(0.49), q);
    CHECK(p.decided_by == "request");
    CHECK(p.variants == q.variants);
    CHECK(p.options.certificate == Certificate::contraction);
    CHECK(p.warm_grid.empty());
  }
  SECTION("under mpirun a bound is solved as named") {
    SolveRequest q;
    q.distributed = true;
    const SolvePlan p = fuzzyq::plan_solve(paper, bound_options(0.49), q);
    CHECK(p.decided_by == "request");
    CHECK(p.variants == std::vector<Variant>{Variant::parallel, Variant::serial});
  }
}

TEST_CASE("a bound with no variant named plans the route, from the shape alone", "[plan]") {
  const auto paper = fuzzyq::make_problem("navigation-uniform");
  SECTION("the paper's grid: block-gs-self from zero in the row order") {
    // 9 x 9 x 3 x 3 halves to 5 x 5 x 3 x 3: more than an eighth of the rows.
    const SolvePlan p = fuzzyq::plan_solve(paper, bound_options(0.49), {});
    CHECK(p.decided_by == "goal");
    CHECK(p.variants == std::vector<Variant>{Variant::block_gs_self});
    CHECK(p.options.certificate == Certificate::contraction);
    CHECK(p.options.serial_order == SerialOrder::c);
    CHECK(p.warm_grid.empty());
  }
  const auto fine = fuzzyq::with_uniform_grid(paper, {41, 41, 21, 21});
  SECTION("a fine grid: the value order from the coarse grid solved under the span certificate") {
    const SolvePlan p = fuzzyq::plan_solve(fine, bound_options(0.49), {});
    CHECK(p.variants == std::vector<Variant>{Variant::block_gs_self});
    CHECK(p.options.serial_order == SerialOrder::value);
    CHECK(p.warm_grid == std::vector<std::size_t>{21, 21, 11, 11});
    CHECK(p.warm_variant == Variant::parallel);
    // A plan is data: the same request plans the same route, word for word.
    CHECK(fuzzyq::to_json_text(p) ==
          fuzzyq::to_json_text(fuzzyq::plan_solve(fine, bound_options(0.49), {})));
    const auto json = nlohmann::json::parse(fuzzyq::to_json_text(p));
    CHECK(json.at("warm_grid") == "21,21,11,11");
    CHECK(json.at("variants") == nlohmann::json::array({"block-gs-self"}));
    CHECK(json.at("choices").size() == 4);
  }
  SECTION("a given start is ordered by, and a checkpoint resumed in its plan's order") {
    SolveRequest q;
    q.start = SolveRequest::Start::theta;
    const SolvePlan from_theta = fuzzyq::plan_solve(paper, bound_options(0.49), q);
    CHECK(from_theta.options.serial_order == SerialOrder::value);
    CHECK(from_theta.warm_grid.empty());
    q.start = SolveRequest::Start::checkpoint;
    CHECK(fuzzyq::plan_solve(paper, bound_options(0.49), q).options.serial_order == SerialOrder::c);
    const SolvePlan resumed = fuzzyq::plan_solve(fine, bound_options(0.49), q);
    CHECK(resumed.options.serial_order == SerialOrder::value);
    CHECK(resumed.warm_grid.empty());
  }
  SECTION("what is named is honoured and the rest planned around it") {
    SolveRequest q;
    q.certificate = Certificate::span;
    const SolvePlan span = fuzzyq::plan_solve(fine, bound_options(0.49), q);
    CHECK(span.variants == std::vector<Variant>{Variant::parallel});
    CHECK(span.options.certificate == Certificate::span);
    q = {};
    q.serial_order = SerialOrder::matlab;
    CHECK(fuzzyq::plan_solve(fine, bound_options(0.49), q).variants ==
          std::vector<Variant>{Variant::serial_self});
    q = {};
    q.serial_order = SerialOrder::value;  // on the paper's grid: a coarse start to order by
    const SolvePlan value = fuzzyq::plan_solve(paper, bound_options(0.49), q);
    CHECK(value.options.serial_order == SerialOrder::value);
    CHECK(value.warm_grid == fuzzyq::coarse_grid(paper));
    CHECK(std::count_if(value.choices.begin(), value.choices.end(),
                        [](const fuzzyq::PlanChoice& c) { return c.what == "warm_grid"; }) == 1);
    q = {};
    q.warm_grid = {5, 5, 3, 3};
    const SolvePlan warm = fuzzyq::plan_solve(paper, bound_options(0.49), q);
    CHECK(warm.warm_grid == q.warm_grid);
    CHECK(warm.warm_variant == Variant::parallel);
    CHECK(warm.options.serial_order == SerialOrder::value);
  }
}

TEST_CASE("every planned route ends within its certified bound of the fixed point",
          "[plan][theory]") {
  const auto paper = fuzzyq::make_problem("navigation-uniform");
  // The paper's grid (block-gs-self from zero) and one fine enough for a coarse start.
  for (const auto& problem : {paper, fuzzyq::with_uniform_grid(paper, {17, 17, 5, 5})}) {
    const fuzzyq::CompiledModel table = fuzzyq::compile_model(problem);
    SolverOptions tight;
    tight.delta = 1e-12;
    tight.max_iter = 100000;
    const auto star = fuzzyq::solve(table, Variant::parallel_self, tight);
    REQUIRE(star.converged());
    std::vector<SolveRequest> requests(5);
    requests[1].certificate = Certificate::span;
    requests[2].serial_order = SerialOrder::matlab;
    requests[3].serial_order = SerialOrder::value;
    requests[4].variants = {Variant::parallel, Variant::serial_self};
    for (const SolveRequest& q : requests) {
      const SolvePlan plan = fuzzyq::plan_solve(problem, bound_options(0.49), q);
      INFO(problem.partition.size() << " states, route " << plan.route);
      for (const auto& r : run(problem, plan)) {
        INFO(fuzzyq::to_string(r.variant));
        REQUIRE(r.converged());
        CHECK(r.error_bound() <= 0.49);
        CHECK(distance(r.theta, star.theta) <= r.error_bound() + 1e-9);
      }
    }
  }
}

TEST_CASE("a recorded plan replays as it was, and a record that is no plan is refused", "[plan]") {
  const auto paper = fuzzyq::make_problem("navigation-uniform");
  const auto fine = fuzzyq::with_uniform_grid(paper, {17, 17, 5, 5});
  const SolvePlan p = fuzzyq::plan_solve(fine, bound_options(0.49), {});
  const SolvePlan r = fuzzyq::replay_plan(fuzzyq::to_json_text(p), fine, bound_options(0.49), "t");
  CHECK(r.decided_by == "replay");
  CHECK(r.variants == p.variants);
  CHECK(r.options.certificate == p.options.certificate);
  CHECK(r.options.serial_order == p.options.serial_order);
  CHECK(r.warm_grid == p.warm_grid);
  CHECK(r.warm_variant == p.warm_variant);
  CHECK(r.route == p.route);
  CHECK(r.choices.size() == p.choices.size());
  CHECK(run(fine, r)[0].theta == run(fine, p)[0].theta);

  auto record = nlohmann::json::parse(fuzzyq::to_json_text(p));
  const auto refused = [&](nlohmann::json doc, const fuzzyq::Problem& on, const char* what) {
    CHECK_THROWS_WITH(fuzzyq::replay_plan(doc.dump(), on, bound_options(0.49), "t"),
                      Catch::Matchers::Contains(what));
  };
  refused(record, fuzzyq::make_problem("dc-motor"), "has 4 counts for the problem's 2");
  auto finer = record;
  finer["warm_grid"] = "19,17,5,5";
  refused(finer, fine, "19 centers in dimension 0");
  auto bad_count = record;
  bad_count["warm_grid"] = "9,x,3,3";
  refused(bad_count, fine, "'x' is not a count");
  auto bad_variant = record;
  bad_variant["variants"] = {"fast"};
  refused(bad_variant, fine, "unknown variant 'fast'");
  auto span = record;
  span["certificate"] = "span";
  refused(span, fine, "holds for parallel only");
  auto missing = record;
  missing.erase("serial_order");
  refused(missing, fine, "solve_plan");
  CHECK_THROWS_AS(fuzzyq::replay_plan("{", fine, bound_options(0.49), "t"), fuzzyq::InputError);
}

// SPDX-License-Identifier: MIT
// The solve job (fuzzyq/solve_job.hpp), which the command line and Python both run: it adds
// nothing to the plan's bits (a job equals its steps done by hand), refuses before any work what
// it can, starts from a saved solution as from its interpolated theta, and a job stopped and
// resumed from its checkpoint ends bitwise where the uninterrupted one does.
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/solution_files.hpp"
#include "fuzzyq/solve_job.hpp"
#include "fuzzyq/solve_plan.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/warm_start.hpp"

using Catch::Matchers::Contains;
using fuzzyq::FrontEnd;
using fuzzyq::SolveJob;
using fuzzyq::SolverOptions;
using fuzzyq::Variant;

namespace {

// A directory of its own under the temporary one, removed with this.
struct Scratch {
  std::filesystem::path path;
  explicit Scratch(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             ("fuzzyq-job-test-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

fuzzyq::ProblemDefinition navigation(std::vector<std::size_t> grid) {
  fuzzyq::ProblemDefinition def = fuzzyq::builtin_definition("navigation-uniform");
  def.problem = fuzzyq::with_uniform_grid(std::move(def.problem), grid);
  return def;
}

SolverOptions bound(double b) {
  SolverOptions o;
  o.bound = b;
  o.threads = 2;
  return o;
}

// The job of the plan for `variants` (none: the planner's), from the start given.
SolveJob job_of(const fuzzyq::Problem& problem, const SolverOptions& options,
                std::vector<Variant> variants = {},
                fuzzyq::SolveRequest::Start start = fuzzyq::SolveRequest::Start::none) {
  fuzzyq::SolveRequest request;
  request.variants = std::move(variants);
  request.start = start;
  SolveJob job;
  job.plan = fuzzyq::plan_solve(problem, options, request);
  return job;
}

}  // namespace

TEST_CASE("a job's results are its plan's steps done by hand, bitwise", "[job]") {
  const fuzzyq::Problem fine = navigation({17, 17, 5, 5}).problem;
  const SolveJob job = job_of(fine, bound(0.49));
  REQUIRE(!job.plan.warm_grid.empty());  // the route with a coarse grid, the most steps
  const fuzzyq::SolveJobResult got = fuzzyq::run_solve_job(fine, job);

  const fuzzyq::CompiledModel table = fuzzyq::compile_model(fine);
  std::vector<fuzzyq::SolveStart> starts;
  for (Variant v : job.plan.variants) {
    const fuzzyq::CoarseStart c = fuzzyq::solve_coarse_grid(
        fine, {job.plan.warm_grid, job.plan.warm_variant}, v, job.plan.options);
    starts.push_back({fuzzyq::interpolate_theta(c.grid, c.theta, fine), 0, {}});
  }
  const auto want = fuzzyq::solve_all(table, job.plan.variants, job.plan.options, {}, starts);
  REQUIRE(got.results.size() == want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    CHECK(got.results[k].iterations == want[k].iterations);
    CHECK(got.results[k].theta == want[k].theta);
    REQUIRE(got.warm_starts[k].has_value());
    CHECK(got.warm_starts[k]->grid == job.plan.warm_grid);
    CHECK(got.warm_starts[k]->seconds > 0.0);
  }
  CHECK_FALSE(got.stopped);
}

TEST_CASE("a job given a table compiles nothing and solves that table", "[job]") {
  const fuzzyq::Problem p = navigation({9, 9, 3, 3}).problem;
  SolveJob job = job_of(p, bound(0.49), {Variant::serial});
  job.table = std::make_shared<const fuzzyq::CompiledModel>(fuzzyq::compile_model(p));
  const fuzzyq::SolveJobResult got = fuzzyq::run_solve_job(p, job);
  CHECK(got.table == job.table);
  CHECK(got.compile_seconds == 0.0);
  CHECK(got.results[0].theta == fuzzyq::solve(*job.table, Variant::serial, job.plan.options).theta);
}

TEST_CASE("a job refuses before any work what it can, naming the option as its front end does",
          "[job]") {
  const fuzzyq::Problem p = navigation({9, 9, 3, 3}).problem;
  SolveJob job = job_of(p, bound(0.49), {Variant::parallel});
  std::atomic<int> models{0};
  job.compile.stop_requested = [&] {  // asked before each block of model calls
    ++models;
    return false;
  };

  SECTION("two starts") {
    job.start.warm_start = "somewhere";
    job.start.resume = "elsewhere";
    CHECK_THROWS_WITH(fuzzyq::run_solve_job(p, job),
                      Contains("--warm-start and --resume are both starts"));
    job.front = FrontEnd::python;
    job.start.warm_start.clear();
    job.start.theta0.assign(p.partition.size() * p.actions.size(), 0.0);
    CHECK_THROWS_WITH(fuzzyq::run_solve_job(p, job), Contains("theta0 and resume are both starts"));
  }
  SECTION("a memory limit below the need") {
    job.max_memory = 1000;
    job.max_memory_text = "1000";
    CHECK_THROWS_AS(fuzzyq::run_solve_job(p, job), fuzzyq::ResourceError);
    CHECK_THROWS_WITH(fuzzyq::run_solve_job(p, job), Contains("--max-memory 1000"));
    job.front = FrontEnd::python;
    CHECK_THROWS_WITH(fuzzyq::run_solve_job(p, job), Contains("max_memory = 1000"));
  }
  SECTION("checkpoints every 0 seconds") {
    job.checkpoint_every = 0.0;
    CHECK_THROWS_WITH(fuzzyq::run_solve_job(p, job), Contains("--checkpoint-every '0'"));
  }
  SECTION("a wisdom file that is not one") {
    const Scratch dir("wisdom");
    std::filesystem::create_directories(dir.path);
    job.wisdom = dir.path / "wisdom.json";
    { std::ofstream(job.wisdom) << "not json"; }
    CHECK_THROWS_WITH(fuzzyq::run_solve_job(p, job), Contains("--wisdom '"));
  }
  SECTION("a theta0 of the wrong size") {
    job.front = FrontEnd::python;
    job.start.theta0.assign(3, 0.0);
    CHECK_THROWS_WITH(fuzzyq::run_solve_job(p, job), Contains("3 values for the problem's"));
  }
  CHECK(models == 0);
}

TEST_CASE("a start from a saved solution is its theta interpolated; another model's is refused",
          "[job]") {
  const fuzzyq::ProblemDefinition coarse = navigation({9, 9, 3, 3});
  const fuzzyq::ProblemDefinition fine = navigation({13, 13, 5, 5});
  const Scratch dir("solution");
  const auto saved =
      fuzzyq::solve(fuzzyq::compile_model(coarse.problem), Variant::serial, bound(0.5));
  fuzzyq::save_solution(dir.path, coarse.problem, {saved}, fuzzyq::to_problem_file(coarse));

  SolveJob job =
      job_of(fine.problem, bound(0.49), {Variant::parallel}, fuzzyq::SolveRequest::Start::theta);
  job.start.warm_start = dir.path;
  const fuzzyq::SolveJobResult got = fuzzyq::run_solve_job(fine.problem, job);
  fuzzyq::SolveStart start{
      fuzzyq::interpolate_theta(coarse.problem, saved.theta, fine.problem), 0, {}};
  const auto want = fuzzyq::solve_all(fuzzyq::compile_model(fine.problem), {Variant::parallel},
                                      job.plan.options, {}, {start});
  CHECK(got.results[0].theta == want[0].theta);
  REQUIRE(got.warm_starts[0].has_value());
  CHECK(got.warm_starts[0]->solution == dir.path);
  CHECK(got.warm_starts[0]->variant == "serial");

  const fuzzyq::ProblemDefinition car = fuzzyq::builtin_definition("car-on-hill");
  SolveJob other = job_of(car.problem, bound(0.49), {Variant::parallel});
  other.start.warm_start = dir.path;
  other.front = FrontEnd::python;
  CHECK_THROWS_AS(fuzzyq::run_solve_job(car.problem, other), fuzzyq::InputError);
  CHECK_THROWS_WITH(fuzzyq::run_solve_job(car.problem, other),
                    Contains("warm_start = " + dir.path.string() + " is a solution of model"));
}

TEST_CASE("a job stopped after some sweeps resumes from its checkpoint to the same bits", "[job]") {
  const fuzzyq::Problem p = navigation({13, 13, 5, 5}).problem;
  SolverOptions o = bound(0.0);
  o.delta = 1e-3;
  SolveJob whole = job_of(p, o, {Variant::parallel, Variant::serial});
  const fuzzyq::SolveJobResult uninterrupted = fuzzyq::run_solve_job(p, whole);

  const Scratch dir("checkpoint");
  SolveJob first = whole;
  std::atomic<int> sweeps{0};
  first.progress = [&](const fuzzyq::IterationReport&) {
    ++sweeps;
    return fuzzyq::ObserverAction::proceed;
  };
  first.stop = [&] { return sweeps >= 10; };
  first.checkpoint = dir.path;
  const fuzzyq::SolveJobResult stopped = fuzzyq::run_solve_job(p, first);
  REQUIRE(stopped.stopped);
  CHECK_THAT(stopped.where_stopped, Contains("parallel after sweep"));
  CHECK(stopped.results[0].iterations < uninterrupted.results[0].iterations);

  SolveJob rest = whole;
  rest.start.resume = dir.path;
  const fuzzyq::SolveJobResult resumed = fuzzyq::run_solve_job(p, rest);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(resumed.results[k].iterations == uninterrupted.results[k].iterations);
    CHECK(resumed.results[k].theta == uninterrupted.results[k].theta);
  }
}

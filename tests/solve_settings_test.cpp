// SPDX-License-Identifier: MIT
// The settings both front ends parse into (fuzzyq/solve_settings.hpp): the problem's options with
// the named ones on top, the plan made or replayed, and each refusal naming the option as the
// front end that gave it spells it.
#include <catch2/catch.hpp>
#include <string>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/solve_settings.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using fuzzyq::FrontEnd;
using fuzzyq::SolveSettings;

namespace {

const fuzzyq::ProblemDefinition& paper() {
  static const fuzzyq::ProblemDefinition def = fuzzyq::builtin_definition("navigation-uniform");
  return def;
}

SolveSettings settings(FrontEnd front) {
  SolveSettings s;
  s.front = front;
  return s;
}

}  // namespace

TEST_CASE("named settings override the problem's, and unset ones keep it", "[settings]") {
  SolveSettings s = settings(FrontEnd::python);
  s.gamma = 0.9;
  s.serial_order = "matlab";
  s.threads = 3;
  const fuzzyq::SolverOptions o = fuzzyq::solver_options(paper().options, s);
  CHECK(o.gamma == 0.9);
  CHECK(o.delta == paper().options.delta);
  CHECK(o.max_iter == paper().options.max_iter);
  CHECK(o.serial_order == fuzzyq::SerialOrder::matlab);
  CHECK(o.threads == 3);
}

TEST_CASE("a refused setting is named as its front end spells it", "[settings]") {
  for (const FrontEnd front : {FrontEnd::command_line, FrontEnd::python}) {
    const bool cli = front == FrontEnd::command_line;
    INFO((cli ? "command line" : "python"));
    SolveSettings s = settings(front);
    s.gamma = 1.5;
    CHECK_THROWS_WITH(fuzzyq::solver_options(paper().options, s),
                      StartsWith(cli ? "--gamma: gamma = 1.5" : "gamma = 1.5"));
    s = settings(front);
    s.serial_order = "zig";
    CHECK_THROWS_WITH(fuzzyq::solver_options(paper().options, s),
                      StartsWith(cli ? "--serial-order 'zig': " : "serial_order = 'zig': "));
    s = settings(front);
    s.warm_variant = "serial";
    const fuzzyq::SolverOptions o = fuzzyq::solver_options(paper().options, s);
    CHECK_THROWS_WITH(fuzzyq::plan_of(paper().problem, o, s),
                      Contains(cli ? "--warm-variant 'serial' names the variant of --warm-grid's"
                                   : "warm_variant = 'serial' names the variant of warm_grid's"));
    s.warm_grid = {20, 5, 3, 3};
    CHECK_THROWS_WITH(fuzzyq::plan_of(paper().problem, o, s),
                      StartsWith(cli ? "--warm-grid '20,5,3,3': 20 centers"
                                     : "warm_grid = 20,5,3,3: 20 centers"));
    s.warm_grid = {5, 5, 3, 3};
    s.warm_variant = "both";
    CHECK_THROWS_WITH(fuzzyq::plan_of(paper().problem, o, s), Contains("names 2 variants"));
  }
}

TEST_CASE("a replayed plan is the recorded one, and refuses a route named beside it",
          "[settings]") {
  SolveSettings s = settings(FrontEnd::command_line);
  s.bound = 0.49;
  const fuzzyq::SolverOptions o = fuzzyq::solver_options(paper().options, s);
  const fuzzyq::SolvePlan made = fuzzyq::plan_of(paper().problem, o, s);
  s.replay = fuzzyq::to_json_text(made);
  s.replay_where = "--plan 'dir'";
  const fuzzyq::SolvePlan replayed = fuzzyq::plan_of(paper().problem, o, s);
  CHECK(replayed.decided_by == "replay");
  CHECK(replayed.variants == made.variants);
  CHECK(replayed.options.serial_order == made.options.serial_order);
  s.variants = {fuzzyq::Variant::parallel};
  CHECK_THROWS_WITH(
      fuzzyq::plan_of(paper().problem, o, s),
      Contains("--plan 'dir' replays a recorded route") && Contains("give no --variant with it"));
}

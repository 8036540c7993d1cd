// SPDX-License-Identifier: MIT
#include <unistd.h>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/plan_wisdom.hpp"
#include "fuzzyq/plan_wisdom_file.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

using Catch::Matchers::Contains;

TEST_CASE("a measured plan is kept, reused for the same shape, and changes no bit", "[plan]") {
  fuzzyq::clear_plan_wisdom();
  const auto p = fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {13, 13, 5, 5});
  const fuzzyq::CompiledModel table = fuzzyq::compile_model(p);
  fuzzyq::SolverOptions o;
  o.threads = 2;
  o.max_iter = 40;
  o.plan = fuzzyq::PlanMode::measure;
  const auto measured = fuzzyq::solve(table, fuzzyq::Variant::parallel, o);
  REQUIRE(measured.plan.decided_by == "measure");
  const fuzzyq::PlanWisdom kept = fuzzyq::plan_wisdom();
  REQUIRE(kept.size() == 1);
  CHECK(kept.begin()->second.body == measured.plan.body);
  CHECK(kept.begin()->first.find(fuzzyq::cpu_model_name()) == 0);

  o.plan = fuzzyq::PlanMode::automatic;
  const auto recalled = fuzzyq::solve(table, fuzzyq::Variant::parallel, o);
  CHECK(recalled.plan.decided_by == "wisdom");
  CHECK(recalled.plan.body == measured.plan.body);
  CHECK(recalled.plan.measured.size() == measured.plan.measured.size());
  CHECK(recalled.theta == measured.theta);
  // Estimate ignores it; other threads are another key.
  o.plan = fuzzyq::PlanMode::estimate;
  CHECK(fuzzyq::solve(table, fuzzyq::Variant::parallel, o).plan.decided_by == "estimate");
  o.plan = fuzzyq::PlanMode::automatic;
  o.threads = 1;
  CHECK(fuzzyq::solve(table, fuzzyq::Variant::parallel, o).plan.decided_by != "wisdom");
  // A kept cell order is taken only by a solve that may sweep cells (sweep_planner.hpp's
  // may_sweep_cells, which the memory estimate reads too): not by one capped below 20 sweeps.
  o.threads = 2;
  fuzzyq::remember_plan(kept.begin()->first, {"cells", {}});
  CHECK(fuzzyq::solve(table, fuzzyq::Variant::parallel, o).plan.body == "cells");
  o.max_iter = 10;
  const auto capped = fuzzyq::solve(table, fuzzyq::Variant::parallel, o);
  CHECK(capped.plan.decided_by == "estimate");
  CHECK(capped.plan.body != "cells");
  fuzzyq::remember_plan(kept.begin()->first, kept.begin()->second);
  o.max_iter = 40;

  // Through a file: written, cleared, read back the same; a second writer's entries are kept.
  const auto dir =
      std::filesystem::temp_directory_path() / ("fuzzyq-wisdom-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "wisdom.json";
  fuzzyq::write_plan_wisdom(file);
  fuzzyq::clear_plan_wisdom();
  fuzzyq::remember_plan("another machine", {"rows", {}});
  fuzzyq::write_plan_wisdom(file);
  fuzzyq::clear_plan_wisdom();
  fuzzyq::read_plan_wisdom(file);
  const fuzzyq::PlanWisdom back = fuzzyq::plan_wisdom();
  CHECK(back.size() == 2);
  CHECK(back.at(kept.begin()->first).body == kept.begin()->second.body);
  CHECK(back.at(kept.begin()->first).measured.size() == kept.begin()->second.measured.size());
  // A missing file holds none; a damaged one is refused with its name and entry.
  fuzzyq::clear_plan_wisdom();
  CHECK_NOTHROW(fuzzyq::read_plan_wisdom(dir / "none.json"));
  CHECK(fuzzyq::plan_wisdom().empty());
  {
    std::ofstream out(dir / "bad.json");
    out << R"({"format": "fuzzyq-plan-wisdom", "format_version": 1, "entries": [)"
        << R"({"key": "k", "body": "fastest", "measured": []}]})";
  }
  CHECK_THROWS_AS(fuzzyq::read_plan_wisdom(dir / "bad.json"), fuzzyq::InputError);
  CHECK_THROWS_WITH(fuzzyq::read_plan_wisdom(dir / "bad.json"),
                    Contains("bad.json") && Contains("'fastest'"));
  {
    std::ofstream out(dir / "slow.json");
    out << R"({"format": "fuzzyq-plan-wisdom", "format_version": 1, "entries": [)"
        << R"({"key": "k", "body": "rows", "measured": [{"body": "rows", "seconds": [-1]}]}]})";
  }
  CHECK_THROWS_WITH(fuzzyq::read_plan_wisdom(dir / "slow.json"),
                    Contains("slow.json") && Contains("at -1 s, not a positive number"));
  {
    std::ofstream out(dir / "auto.json");
    out << R"({"format": "fuzzyq-plan-wisdom", "format_version": 1, "entries": [)"
        << R"({"key": "k", "body": "auto", "measured": []}]})";
  }
  CHECK_THROWS_WITH(fuzzyq::read_plan_wisdom(dir / "auto.json"),
                    Contains("'auto', not rows, split9, cells"));
  {
    std::ofstream out(dir / "other.json");
    out << R"({"format": "fuzzyq-table"})";
  }
  CHECK_THROWS_WITH(fuzzyq::read_plan_wisdom(dir / "other.json"), Contains("is not a wisdom file"));
  std::filesystem::remove_all(dir);
  fuzzyq::clear_plan_wisdom();
}

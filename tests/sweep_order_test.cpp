// SPDX-License-Identifier: MIT
// The sweep plan (fuzzyq/sweep_plan.hpp): the Jacobi variants give the same bits in every sweep
// order, plan mode and thread count, with the paper's count; the plan is recorded and replays.
#include <algorithm>
#include <catch2/catch.hpp>
#include <random>
#include <string>
#include <vector>

#include "fuzzyq/kernels/theta_layout.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/problems/registry.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "random_problem.hpp"
#include "sweep_planner.hpp"

using fuzzyq::PlanMode;
using fuzzyq::SolverOptions;
using fuzzyq::SweepOrder;
using fuzzyq::Variant;

namespace {
fuzzyq::CompileOptions stencil_layout() {
  fuzzyq::CompileOptions c;
  c.layout = fuzzyq::Layout::stencil;
  return c;
}

SolverOptions with_order(SolverOptions o, SweepOrder order, int threads) {
  o.sweep_order = order;
  o.threads = threads;
  return o;
}
}  // namespace

TEST_CASE("every sweep plan gives the same bits: the paper's problem, any order, mode and threads",
          "[solver][cells][plan]") {
  // 4-D with 9 actions: three bodies, the row order over row-major and split9 theta and the cells.
  const auto model = fuzzyq::compile_model(fuzzyq::navigation_uniform_problem(), stencil_layout());
  for (Variant v : {Variant::parallel, Variant::parallel_self}) {
    INFO(to_string(v));
    const auto rows = fuzzyq::solve(model, v, with_order({}, SweepOrder::rows, 2));
    CHECK(rows.options.sweep_order == SweepOrder::rows);
    CHECK(rows.plan.body == "rows");
    CHECK(rows.plan.layout == "row-major");
    CHECK(rows.plan.decided_by == "option");
    if (v == Variant::parallel) CHECK(rows.iterations == 343);
    // The lean baseline copy (kernels/src/target.hpp) has no split9 body, and says so.
    const bool split9 = fuzzyq::kernels::split9_sweeps_built();
    if (split9) {
      const auto split = fuzzyq::solve(model, v, with_order({}, SweepOrder::split9, 2));
      CHECK(split.plan.body == "split9");
      CHECK(split.plan.layout == "split9");
      CHECK(split.options.sweep_order == SweepOrder::split9);
      CHECK(split.theta == rows.theta);
      CHECK(split.deltas == rows.deltas);
    } else {
      CHECK_THROWS_WITH(fuzzyq::solve(model, v, with_order({}, SweepOrder::split9, 2)),
                        Catch::Contains("no split9 body"));
    }
    for (int threads : {1, 2, 4}) {
      const auto cells = fuzzyq::solve(model, v, with_order({}, SweepOrder::cells, threads));
      CHECK(cells.plan.body == "cells");
      CHECK(cells.plan.layout == "row-major");
      CHECK(cells.theta == rows.theta);
      CHECK(cells.deltas == rows.deltas);
      for (PlanMode mode : {PlanMode::automatic, PlanMode::estimate, PlanMode::measure}) {
        SolverOptions o = with_order({}, SweepOrder::automatic, threads);
        o.plan = mode;
        const auto planned = fuzzyq::solve(model, v, o);
        CHECK(planned.theta == rows.theta);
        CHECK(planned.deltas == rows.deltas);
        CHECK(planned.options.sweep_order != SweepOrder::automatic);
        CHECK(planned.plan.body == to_string(planned.options.sweep_order));
        if (mode == PlanMode::estimate) CHECK(planned.plan.decided_by == "estimate");
        if (mode == PlanMode::measure) {
          // Every body timed on the solve's own sweeps, the winner the fastest by its best.
          REQUIRE(planned.plan.decided_by == "measure");
          const std::vector<std::string> names =
              split9 ? std::vector<std::string>{"rows", "split9", "cells"}
                     : std::vector<std::string>{"rows", "cells"};
          REQUIRE(planned.plan.measured.size() == names.size());
          std::string fastest;
          double fastest_seconds = 1e300;
          for (std::size_t k = 0; k < names.size(); ++k) {
            const auto& t = planned.plan.measured[k];
            CHECK(t.body == names[k]);
            REQUIRE_FALSE(t.seconds.empty());
            CHECK(t.seconds.size() <= 2);
            const double best = *std::min_element(t.seconds.begin(), t.seconds.end());
            CHECK(best > 0.0);
            if (best < fastest_seconds) fastest = t.body, fastest_seconds = best;
          }
          CHECK(planned.plan.body == fastest);
        }
        // Replayed: the recorded order gives the recorded body and the same bits.
        const auto replay = fuzzyq::solve(model, v, planned.options);
        CHECK(replay.plan.body == planned.plan.body);
        CHECK(replay.plan.decided_by == "option");
        CHECK(replay.theta == rows.theta);
      }
    }
  }
}

TEST_CASE("every sweep plan gives the same bits: 2 actions with terminal rows, row-major",
          "[solver][cells][plan]") {
  // The car on the hill: the row order is the generic row-major body.
  const auto model = fuzzyq::compile_model(fuzzyq::make_problem("car-on-hill"), stencil_layout());
  SolverOptions o;
  o.gamma = 0.95;
  for (Variant v : {Variant::parallel, Variant::parallel_self}) {
    INFO(to_string(v));
    const auto rows = fuzzyq::solve(model, v, with_order(o, SweepOrder::rows, 2));
    const auto cells = fuzzyq::solve(model, v, with_order(o, SweepOrder::cells, 2));
    SolverOptions m = with_order(o, SweepOrder::automatic, 2);
    m.plan = PlanMode::measure;
    const auto measured = fuzzyq::solve(model, v, m);
    CHECK(rows.plan.layout == "row-major");
    CHECK(cells.theta == rows.theta);
    CHECK(cells.deltas == rows.deltas);
    CHECK(measured.theta == rows.theta);
    CHECK(measured.plan.decided_by == "measure");
    CHECK(measured.plan.measured.size() == 2);  // no split9 for 2 actions
    // 8 terms per row: the estimate keeps the row order on any machine.
    m.plan = PlanMode::estimate;
    CHECK(fuzzyq::solve(model, v, m).plan.body == "rows");
  }
}

TEST_CASE("the planner: the estimate's rule, the sweeps left, the trials' schedule", "[plan]") {
  using fuzzyq::detail::kCells;
  using fuzzyq::detail::kRows;
  using fuzzyq::detail::kSplit9;
  // (corners, actions, 8-lane cells, split9 fits, max_iter)
  CHECK(fuzzyq::detail::estimated_body(16, 9, true, true) == kCells);
  CHECK(fuzzyq::detail::estimated_body(16, 9, false, true) == kSplit9);
  CHECK(fuzzyq::detail::estimated_body(16, 9, false, false) == kRows);
  CHECK(fuzzyq::detail::estimated_body(16, 15, false, false) == kCells);
  CHECK(fuzzyq::detail::estimated_body(64, 6, false, false) == kCells);
  // 2 to 5 actions: the grouped row body, but for the cells from 3 actions and 64 terms with 8
  // lanes.
  CHECK(fuzzyq::detail::estimated_body(64, 2, true, false) == kRows);
  CHECK(fuzzyq::detail::estimated_body(16, 3, true, false) == kRows);
  CHECK(fuzzyq::detail::estimated_body(64, 3, true, false) == kCells);
  CHECK(fuzzyq::detail::estimated_body(64, 5, false, false) == kRows);
  CHECK(fuzzyq::detail::estimated_body(4, 5, true, false) == kRows);
  CHECK(fuzzyq::detail::estimated_body(16, 4, true, false) == kCells);
  CHECK(fuzzyq::detail::estimated_body(16, 5, true, false, 19) == kRows);
  CHECK(fuzzyq::detail::estimated_body(4, 25, false, false) == kRows);
  CHECK(fuzzyq::detail::estimated_body(4, 2, true, false) == kRows);
  // A solve capped below the sweeps that pay for the cell table never estimates the cells.
  CHECK(fuzzyq::detail::estimated_body(16, 9, true, true, 19) == kSplit9);
  CHECK(fuzzyq::detail::estimated_body(16, 9, true, true, 20) == kCells);
  CHECK(fuzzyq::detail::estimated_body(64, 6, false, false, 19) == kRows);
  // delta_k <= gamma^(k-1) delta_1: from 1 to 0.01 at gamma 0.98 in ceil(log 0.01 / log 0.98).
  CHECK(fuzzyq::detail::estimated_sweeps_left(1.0, 0.01, 0.98, 1000) == 228);
  CHECK(fuzzyq::detail::estimated_sweeps_left(1.0, 0.01, 0.98, 50) == 50);
  CHECK(fuzzyq::detail::estimated_sweeps_left(0.001, 0.01, 0.98, 1000) == 0);
  CHECK(fuzzyq::detail::estimated_sweeps_left(1.0, 0.01, 0.0, 1000) == 1);

  // Each body once, then those within 25% of the best once more.
  fuzzyq::detail::PlanTrials clear(kRows, {kRows, kCells});
  REQUIRE(clear.next() == kRows);
  clear.record(1.0);
  REQUIRE(clear.next() == kCells);
  clear.record(1.3);
  CHECK(clear.decided());  // cells clearly slower, rows alone within 25%: no second round
  CHECK_FALSE(clear.next());
  CHECK(clear.winner() == kRows);

  fuzzyq::detail::PlanTrials close(kCells, {kRows, kSplit9, kCells});
  for (const fuzzyq::detail::Body body : {kCells, kRows, kSplit9}) {
    REQUIRE(close.next() == body);
    close.record(body == kCells ? 1.0 : body == kRows ? 0.95 : 2.0);
  }
  // split9 is out; cells and rows again.
  REQUIRE(close.next() == kCells);
  close.record(1.1);
  REQUIRE(close.next() == kRows);
  close.record(0.97);
  CHECK(close.decided());
  CHECK(close.winner() == kRows);
  const auto timings = close.timings();
  REQUIRE(timings.size() == 3);
  CHECK(timings[0].body == "rows");
  CHECK(timings[0].seconds == std::vector<double>{0.95, 0.97});
  CHECK(timings[1].body == "split9");
  CHECK(timings[1].seconds == std::vector<double>{2.0});
  CHECK(timings[2].seconds == std::vector<double>{1.0, 1.1});
}

TEST_CASE("the Gauss-Seidel variants keep row order; CSR tables have no cell order",
          "[solver][cells]") {
  std::mt19937_64 rng(80);
  const auto csr = fuzzyq::CompiledModel(fuzzyq::test::random_table(rng, {100, 3, 4}));
  CHECK_THROWS_WITH(fuzzyq::solve(csr, Variant::parallel, with_order({}, SweepOrder::cells, 1)),
                    Catch::Contains("needs the stencil layout"));
  CHECK(fuzzyq::solve(csr, Variant::parallel, with_order({}, SweepOrder::automatic, 1))
            .options.sweep_order == SweepOrder::rows);
  const auto stencil =
      fuzzyq::compile_model(fuzzyq::navigation_uniform_problem(), stencil_layout());
  for (Variant v : {Variant::serial, Variant::block_gs_self}) {
    const auto r = fuzzyq::solve(stencil, v, with_order({}, SweepOrder::cells, 2));
    CHECK(r.options.sweep_order == SweepOrder::rows);
  }
  CHECK_THROWS_WITH(fuzzyq::solve(csr, Variant::parallel, with_order({}, SweepOrder::split9, 1)),
                    Catch::Contains("needs the stencil layout"));
  const auto car = fuzzyq::compile_model(fuzzyq::make_problem("car-on-hill"), stencil_layout());
  CHECK_THROWS_WITH(fuzzyq::solve(car, Variant::parallel, with_order({}, SweepOrder::split9, 1)),
                    Catch::Contains("split9 needs 9 actions"));
  CHECK(fuzzyq::parse_sweep_order("auto") == SweepOrder::automatic);
  CHECK(fuzzyq::parse_sweep_order("split9") == SweepOrder::split9);
  CHECK_THROWS_WITH(fuzzyq::parse_sweep_order("diagonal"),
                    Catch::Contains("unknown sweep order 'diagonal'"));
}

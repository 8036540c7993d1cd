// SPDX-License-Identifier: MIT
// SolverOptions::sweep_order: the Jacobi variants over a stencil table's cell-major form give the
// row order's solution (bitwise where the row bodies sum as the reference does, to rounding for
// the split9 body), bitwise across thread counts, with the paper's count; the choice is recorded.
#include <catch2/catch.hpp>
#include <random>

#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/problems/registry.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "random_problem.hpp"

using fuzzyq::SolverOptions;
using fuzzyq::SweepOrder;
using fuzzyq::Variant;
using fuzzyq::test::max_abs_diff;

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

TEST_CASE("the paper's problem in cell order: its counts, theta to rounding, any thread count",
          "[solver][cells]") {
  const auto model = fuzzyq::compile_model(fuzzyq::navigation_uniform_problem(), stencil_layout());
  for (Variant v : {Variant::parallel, Variant::parallel_self}) {
    INFO(to_string(v));
    const auto rows = fuzzyq::solve(model, v, with_order({}, SweepOrder::rows, 2));
    const auto cells = fuzzyq::solve(model, v, with_order({}, SweepOrder::cells, 2));
    CHECK(rows.options.sweep_order == SweepOrder::rows);
    CHECK(cells.options.sweep_order == SweepOrder::cells);
    CHECK(cells.iterations == rows.iterations);
    if (v == Variant::parallel) CHECK(cells.iterations == 343);
    CHECK(max_abs_diff(cells.theta, rows.theta) < 1e-9);
    for (int threads : {1, 4}) {
      const auto again = fuzzyq::solve(model, v, with_order({}, SweepOrder::cells, threads));
      CHECK(again.theta == cells.theta);
      CHECK(again.deltas == cells.deltas);
    }
    // 9 actions: automatic takes the cells.
    CHECK(fuzzyq::solve(model, v, with_order({}, SweepOrder::automatic, 2)).options.sweep_order ==
          SweepOrder::cells);
  }
}

TEST_CASE("cell order equals row order bitwise where the row body sums as the reference",
          "[solver][cells]") {
  // The car on the hill: 2 actions, terminal rows; automatic keeps the row order there.
  const auto model = fuzzyq::compile_model(fuzzyq::make_problem("car-on-hill"), stencil_layout());
  SolverOptions o;
  o.gamma = 0.95;
  for (Variant v : {Variant::parallel, Variant::parallel_self}) {
    INFO(to_string(v));
    const auto automatic = fuzzyq::solve(model, v, with_order(o, SweepOrder::automatic, 2));
    const auto cells = fuzzyq::solve(model, v, with_order(o, SweepOrder::cells, 2));
    CHECK(automatic.options.sweep_order == SweepOrder::rows);
    CHECK(cells.theta == automatic.theta);
    CHECK(cells.deltas == automatic.deltas);
  }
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
  CHECK(fuzzyq::parse_sweep_order("auto") == SweepOrder::automatic);
  CHECK_THROWS_WITH(fuzzyq::parse_sweep_order("diagonal"),
                    Catch::Contains("unknown sweep order 'diagonal'"));
}

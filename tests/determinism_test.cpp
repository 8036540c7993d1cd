// SPDX-License-Identifier: MIT
// Determinism, pinned: every Jacobi variant gives bitwise the same theta and deltas on 1, 2, 3, 4
// and 8 threads, in every layout and sweep order, and on repeated runs; the serial variants and
// block Gauss-Seidel (for a given block count) repeat themselves bitwise; the thread count a
// result records is the one that ran.
#include <tbb/global_control.h>
#include <catch2/catch.hpp>
#include <variant>

#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

using fuzzyq::SolverOptions;
using fuzzyq::SweepOrder;
using fuzzyq::Variant;

namespace {

SolverOptions on(int threads, SweepOrder order = SweepOrder::automatic) {
  SolverOptions o;
  o.threads = threads;
  o.sweep_order = order;
  return o;
}

fuzzyq::CompiledModel compiled(fuzzyq::Layout layout, int threads) {
  fuzzyq::CompileOptions c;
  c.layout = layout;
  c.threads = threads;
  return fuzzyq::compile_model(fuzzyq::navigation_uniform_problem(), c);
}

}  // namespace

TEST_CASE("Jacobi is bitwise the same on 1, 2, 3, 4 and 8 threads, and records them",
          "[solver][determinism]") {
  // Raised so that 8 threads really run on a machine with fewer cores (the CLI does the same).
  const tbb::global_control cap(tbb::global_control::max_allowed_parallelism, 8);
  const auto csr = compiled(fuzzyq::Layout::csr, 1);
  const auto stencil = compiled(fuzzyq::Layout::stencil, 1);
  // The compile, too, is the same table on any thread count.
  const auto& table = std::get<fuzzyq::TransitionTable>(csr.table());
  for (int threads : {2, 3, 8}) {
    const auto again = compiled(fuzzyq::Layout::csr, threads);
    const auto& other = std::get<fuzzyq::TransitionTable>(again.table());
    CHECK(other.row_ptr() == table.row_ptr());
    CHECK(other.col() == table.col());
    CHECK(other.weight() == table.weight());
    CHECK(other.reward() == table.reward());
  }
  for (Variant v : {Variant::parallel, Variant::parallel_self}) {
    for (const auto* model : {&csr, &stencil}) {
      const bool is_stencil = model == &stencil;
      for (SweepOrder order : {SweepOrder::rows, SweepOrder::cells}) {
        if (order == SweepOrder::cells && !is_stencil) continue;
        INFO(to_string(v) << (is_stencil ? " stencil " : " csr ") << to_string(order));
        const auto one = fuzzyq::solve(*model, v, on(1, order));
        CHECK(one.threads == 1);
        for (int threads : {2, 3, 4, 8}) {
          INFO(threads << " threads");
          const auto many = fuzzyq::solve(*model, v, on(threads, order));
          CHECK(many.threads == threads);
          CHECK(many.theta == one.theta);
          CHECK(many.deltas == one.deltas);
        }
        const auto again = fuzzyq::solve(*model, v, on(3, order));
        CHECK(again.theta == one.theta);
      }
    }
  }
}

TEST_CASE("the serial and block variants repeat themselves bitwise", "[solver][determinism]") {
  const tbb::global_control cap(tbb::global_control::max_allowed_parallelism, 4);
  const auto model = compiled(fuzzyq::Layout::stencil, 0);
  for (Variant v : {Variant::serial, Variant::serial_self}) {
    const auto a = fuzzyq::solve(model, v, on(4));
    const auto b = fuzzyq::solve(model, v, on(2));
    CHECK(a.threads == 1);
    CHECK(a.theta == b.theta);
    CHECK(a.deltas == b.deltas);
  }
  for (Variant v : {Variant::block_gs, Variant::block_gs_self}) {
    const auto a = fuzzyq::solve(model, v, on(3));
    const auto b = fuzzyq::solve(model, v, on(3));
    CHECK(a.blocks == 3);
    CHECK(a.threads == 3);
    CHECK(a.theta == b.theta);
    CHECK(a.deltas == b.deltas);
  }
  CHECK(fuzzyq::solve(model, Variant::parallel, on(3)).blocks == 0);
}

TEST_CASE("a result records the threads oneTBB let run, not the ones asked for",
          "[solver][determinism]") {
  // Capped at 2: an arena of 8 runs 2 threads, and says so; block Gauss-Seidel still has the 8
  // blocks asked for, so its result does not depend on the cap.
  const tbb::global_control cap(tbb::global_control::max_allowed_parallelism, 2);
  const auto model = compiled(fuzzyq::Layout::stencil, 0);
  const auto capped = fuzzyq::solve(model, Variant::parallel, on(8));
  CHECK(capped.threads == 2);
  const auto blocks = fuzzyq::solve(model, Variant::block_gs, on(8));
  CHECK(blocks.threads == 2);
  CHECK(blocks.blocks == 8);
}

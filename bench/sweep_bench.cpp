// SPDX-License-Identifier: MIT
// One sweep, in ns per row, for every layout x {1, 2} threads x grid size (args: grid index,
// layout case, threads). Counters: rows/s, ns per row, and the table's bytes streamed per second.
// Benchmarks are registered grid by grid so that each table is built once.
//   build/bench/fuzzyq_bench_sweep --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>
#include <type_traits>

#include "aligned_vector.hpp"
#include "fuzzyq/kernels/cell_table.hpp"
#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "grid_tables.hpp"
#include "random_theta.hpp"

namespace {

using fuzzyq::Layout;
using fuzzyq::kernels::ThetaLayout;

// Layout case: 0 csr, 1 csr-float, 2 stencil over row-major theta, 3 stencil over split9 theta,
// 4 the stencil in cell-major order (Jacobi only).
struct Case {
  Layout layout;
  ThetaLayout theta;
  const char* name;
  bool cells = false;
};

Case layout_case(long arg) {
  switch (arg) {
    case 0:
      return {Layout::csr, ThetaLayout::row_major, "csr"};
    case 1:
      return {Layout::csr_float, ThetaLayout::row_major, "csr-float"};
    case 2:
      return {Layout::stencil, ThetaLayout::row_major, "stencil/row-major"};
    case 3:
      return {Layout::stencil, ThetaLayout::split9, "stencil/split9"};
    default:
      return {Layout::stencil, ThetaLayout::row_major, "stencil/cells", true};
  }
}

template <class Table>
constexpr bool is_stencil = std::is_same_v<std::decay_t<Table>, fuzzyq::StencilTable>;

double jacobi_any(const fuzzyq::CompiledModel& m, ThetaLayout layout,
                  const fuzzyq::bench::AlignedVector& theta, fuzzyq::bench::AlignedVector& next) {
  return std::visit(
      [&](const auto& table) {
        if constexpr (is_stencil<decltype(table)>) {
          return fuzzyq::kernels::jacobi_sweep(table.view(), m.actions(), 0.98, theta, next,
                                               layout);
        } else {
          return fuzzyq::kernels::jacobi_sweep(table.view(), m.actions(), 0.98, theta, next);
        }
      },
      m.table());
}

double gauss_seidel_any(const fuzzyq::CompiledModel& m, ThetaLayout layout,
                        fuzzyq::bench::AlignedVector& theta) {
  return std::visit(
      [&](const auto& table) {
        if constexpr (is_stencil<decltype(table)>) {
          return fuzzyq::kernels::gauss_seidel_sweep(table.view(), m.actions(), 0.98, theta,
                                                     layout);
        } else {
          return fuzzyq::kernels::gauss_seidel_sweep(table.view(), m.actions(), 0.98, theta);
        }
      },
      m.table());
}

void set_counters(benchmark::State& state, const fuzzyq::CompiledModel& m) {
  const double rows = static_cast<double>(m.rows()) * static_cast<double>(state.iterations());
  state.counters["rows/s"] = benchmark::Counter(rows, benchmark::Counter::kIsRate);
  state.counters["ns_per_row"] =
      benchmark::Counter(rows * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["table_bytes/s"] =
      benchmark::Counter(static_cast<double>(m.bytes()) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["bytes_per_row"] = static_cast<double>(m.bytes()) / static_cast<double>(m.rows());
}

// The cell-major form of the grid's stencil table, built on first use and kept beside it.
const fuzzyq::kernels::CellTable& grid_cells(std::size_t grid, const fuzzyq::CompiledModel& m) {
  static std::size_t built_grid = ~std::size_t{0};
  static fuzzyq::kernels::CellTable cells;
  if (built_grid != grid) {
    cells = fuzzyq::kernels::build_cell_table(std::get<fuzzyq::StencilTable>(m.table()).view(),
                                              m.actions());
    built_grid = grid;
  }
  return cells;
}

void BM_jacobi(benchmark::State& state) {
  const auto grid = static_cast<std::size_t>(state.range(0));
  const Case c = layout_case(state.range(1));
  const auto& m = fuzzyq::bench::grid_table(grid, c.layout);
  state.SetLabel(fuzzyq::bench::grid_name(grid) + " " + c.name);
  fuzzyq::bench::AlignedVector theta = fuzzyq::bench::random_theta(m.rows()), next(m.rows());
  tbb::task_arena arena(static_cast<int>(state.range(2)));
  if (c.cells) {
    const auto& cells = grid_cells(grid, m);
    state.counters["rows_per_group"] = cells.rows_per_group();
    for (auto _ : state) {
      arena.execute([&] {
        benchmark::DoNotOptimize(fuzzyq::kernels::jacobi_sweep(cells, 0.98, theta, next));
      });
    }
  } else {
    for (auto _ : state) {
      arena.execute([&] { benchmark::DoNotOptimize(jacobi_any(m, c.theta, theta, next)); });
    }
  }
  set_counters(state, m);
}

void BM_gauss_seidel(benchmark::State& state) {
  const auto grid = static_cast<std::size_t>(state.range(0));
  const Case c = layout_case(state.range(1));
  const auto& m = fuzzyq::bench::grid_table(grid, c.layout);
  state.SetLabel(fuzzyq::bench::grid_name(grid) + " " + c.name);
  fuzzyq::bench::AlignedVector theta = fuzzyq::bench::random_theta(m.rows());
  for (auto _ : state) benchmark::DoNotOptimize(gauss_seidel_any(m, c.theta, theta));
  set_counters(state, m);
}

// Per grid: the Jacobi cases, then the Gauss-Seidel ones, so a grid's tables are built once.
void register_all() {
  for (long grid = 0; grid < static_cast<long>(fuzzyq::bench::kGrids.size()); ++grid) {
    for (long layout : {0, 1, 2, 3, 4}) {
      auto* j = benchmark::RegisterBenchmark("BM_jacobi", BM_jacobi);
      j->ArgNames({"grid", "layout", "threads"})->UseRealTime();
      for (long threads : {1, 2}) j->Args({grid, layout, threads});
      if (layout_case(layout).cells) continue;
      benchmark::RegisterBenchmark("BM_gauss_seidel", BM_gauss_seidel)
          ->ArgNames({"grid", "layout"})
          ->Args({grid, layout})
          ->UseRealTime();
    }
  }
}

const int registered = (register_all(), 0);

}  // namespace

namespace {

// The split9 stencil sweep of the 41 grid with its corners moved into the first 32 states
// (strides 8, 4, 2, 1 and bases 0 to 15), so that the theta it reads stays in L1: what the sweep
// costs when theta costs nothing (the table and the new theta still stream from and to memory).
// Compared with
// BM_jacobi at grid:2/layout:3 it shows how much of the sweep is memory (docs/PERFORMANCE.md).
void BM_jacobi_compute_bound(benchmark::State& state) {
  const auto& m = fuzzyq::bench::grid_table(2, Layout::stencil);
  const auto& real = std::get<fuzzyq::StencilTable>(m.table());
  std::vector<std::int32_t> near(real.base().size());
  for (std::size_t r = 0; r < near.size(); ++r) near[r] = static_cast<std::int32_t>(r * 7 % 16);
  const fuzzyq::StencilTable t(real.states(), real.actions(), {8, 4, 2, 1}, near, real.frac(),
                               real.reward(), real.terminal());
  fuzzyq::bench::AlignedVector theta = fuzzyq::bench::random_theta(t.rows()), next(t.rows());
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    arena.execute([&] {
      benchmark::DoNotOptimize(
          fuzzyq::kernels::jacobi_sweep(t.view(), 9, 0.98, theta, next, ThetaLayout::split9));
    });
  }
  const double rows = static_cast<double>(t.rows()) * static_cast<double>(state.iterations());
  state.counters["ns_per_row"] =
      benchmark::Counter(rows * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel("41x41x21x21 stencil/split9, corners within 32 states (theta in L1)");
}
BENCHMARK(BM_jacobi_compute_bound)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();

}  // namespace

// SPDX-License-Identifier: MIT
// One Jacobi sweep, in ns per row, for every layout x {1, 2} threads x grid size (args: grid index,
// layout, threads). Counters: rows/s and table bytes streamed per second. Benchmarks are ordered by
// grid so that each table is built once.
//   build/bench/fuzzyq_bench_sweep --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "grid_tables.hpp"

namespace {

using fuzzyq::Layout;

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

template <class F>
void sweep_any(const fuzzyq::CompiledModel& m, F&& f) {
  std::visit([&](const auto& table) { f(table.view()); }, m.table());
}

void BM_jacobi(benchmark::State& state) {
  const auto grid = static_cast<std::size_t>(state.range(0));
  const auto layout = static_cast<Layout>(state.range(1));
  const auto& m = fuzzyq::bench::grid_table(grid, layout);
  state.SetLabel(fuzzyq::bench::grid_name(grid) + " " + std::string(to_string(layout)));
  std::vector<double> theta(m.rows(), 1.0), next(m.rows());
  tbb::task_arena arena(static_cast<int>(state.range(2)));
  for (auto _ : state) {
    sweep_any(m, [&](const auto& view) {
      arena.execute([&] {
        benchmark::DoNotOptimize(
            fuzzyq::kernels::jacobi_sweep(view, m.actions(), 0.98, theta, next));
      });
    });
  }
  set_counters(state, m);
}

void BM_gauss_seidel(benchmark::State& state) {
  const auto grid = static_cast<std::size_t>(state.range(0));
  const auto layout = static_cast<Layout>(state.range(1));
  const auto& m = fuzzyq::bench::grid_table(grid, layout);
  state.SetLabel(fuzzyq::bench::grid_name(grid) + " " + std::string(to_string(layout)));
  std::vector<double> theta(m.rows(), 1.0);
  for (auto _ : state) {
    sweep_any(m, [&](const auto& view) {
      benchmark::DoNotOptimize(fuzzyq::kernels::gauss_seidel_sweep(view, m.actions(), 0.98, theta));
    });
  }
  set_counters(state, m);
}

void sweep_args(benchmark::internal::Benchmark* b) {
  for (long grid = 0; grid < static_cast<long>(fuzzyq::bench::kGrids.size()); ++grid) {
    for (long layout : {0, 1, 2}) {
      for (long threads : {1, 2}) b->Args({grid, layout, threads});
    }
  }
}

void gauss_seidel_args(benchmark::internal::Benchmark* b) {
  for (long grid = 0; grid < static_cast<long>(fuzzyq::bench::kGrids.size()); ++grid) {
    for (long layout : {0, 1, 2}) b->Args({grid, layout});
  }
}

BENCHMARK(BM_jacobi)->Apply(sweep_args)->ArgNames({"grid", "layout", "threads"})->UseRealTime();
BENCHMARK(BM_gauss_seidel)->Apply(gauss_seidel_args)->ArgNames({"grid", "layout"})->UseRealTime();

}  // namespace

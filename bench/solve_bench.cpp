// SPDX-License-Identifier: MIT
// Whole jobs: model compile throughput, full solves at 41 x 41 x 21 x 21, and the paper's
// experiment end to end. Each solve runs once per repetition (they take seconds).
//   build/bench/fuzzyq_bench_solve --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include "fuzzyq/solver.hpp"
#include "grid_tables.hpp"

namespace {

using fuzzyq::Layout;
using fuzzyq::Variant;

// Rows per second of the model calls and of building each layout (args: grid, threads).
void BM_compile(benchmark::State& state) {
  const auto grid = static_cast<std::size_t>(state.range(0));
  const fuzzyq::Problem p = fuzzyq::bench::grid_problem(grid);
  fuzzyq::CompileOptions options;
  options.threads = static_cast<int>(state.range(1));
  std::size_t rows = 0;
  for (auto _ : state) {
    const auto m = fuzzyq::compile_model(p, options);
    rows = m.rows();
  }
  state.SetLabel(fuzzyq::bench::grid_name(grid) + " stencil");
  state.counters["rows/s"] =
      benchmark::Counter(static_cast<double>(rows) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_compile)
    ->ArgNames({"grid", "threads"})
    ->Args({2, 1})
    ->Args({2, 2})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

// A full solve of the 41-grid problem (args: variant 0 parallel / 1 serial, threads, and 1 for a
// stop request as the command line and Python give, never granted: the serial sweep then runs in
// slices from a copy of its start).
void BM_solve41(benchmark::State& state) {
  const auto& m = fuzzyq::bench::grid_table(2, Layout::stencil);
  const Variant v = state.range(0) == 0 ? Variant::parallel : Variant::serial;
  fuzzyq::SolverOptions o;
  o.threads = static_cast<int>(state.range(1));
  int iterations = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    const auto r = state.range(2) == 0
                       ? fuzzyq::solve(m, v, o)
                       : fuzzyq::solve(m, v, o, {}, fuzzyq::SolveStart{}, [] { return false; });
    iterations = r.iterations;
    seconds = r.seconds;
  }
  state.SetLabel(std::string("41x41x21x21 stencil ") + std::string(to_string(v)) +
                 (state.range(2) == 0 ? "" : " (stop request)"));
  state.counters["iterations"] = iterations;
  state.counters["ns_per_row"] =
      1e9 * seconds / (static_cast<double>(iterations) * static_cast<double>(m.rows()));
}
BENCHMARK(BM_solve41)
    ->ArgNames({"serial", "threads", "stop"})
    ->Args({0, 2, 0})
    ->Args({0, 1, 0})
    ->Args({1, 1, 0})
    ->Args({1, 1, 1})
    ->Args({0, 2, 1})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

// The paper's experiment as `fuzzyq solve` runs it: compile (auto layout) + parallel + serial.
void BM_paper_experiment(benchmark::State& state) {
  const fuzzyq::Problem p = fuzzyq::navigation_uniform_problem();
  for (auto _ : state) {
    const auto m = fuzzyq::compile_model(p);
    const auto par = fuzzyq::solve(m, Variant::parallel, {});
    const auto ser = fuzzyq::solve(m, Variant::serial, {});
    if (par.iterations != 343 || ser.iterations != 339)
      state.SkipWithError("iteration counts changed");
  }
}
BENCHMARK(BM_paper_experiment)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

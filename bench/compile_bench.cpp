// SPDX-License-Identifier: MIT
// Compile throughput: the model calls of sample_model in rows per second per thread, for the
// built-in pendulum (C++) against the same pendulum as expressions (problems/
// pendulum-swingup-expr.toml, muParser), and for the navigation model's adaptive integrator.
//   build/bench/fuzzyq_bench_compile
#include <benchmark/benchmark.h>

#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/transition_compiler.hpp"

#ifndef FUZZYQ_PROBLEMS_DIR
#define FUZZYQ_PROBLEMS_DIR "problems"
#endif

namespace {

// 0: built-in pendulum, 1: expression pendulum, 2: navigation (41 x 41 x 21 x 21 has 6.7 M rows;
// this is 21 x 21 x 11 x 11).
fuzzyq::Problem problem(long which) {
  switch (which) {
    case 0:
      return fuzzyq::with_uniform_grid(fuzzyq::builtin_definition("pendulum-swingup").problem,
                                       {201, 201});
    case 1:
      return fuzzyq::with_uniform_grid(
          fuzzyq::load_problem_file(FUZZYQ_PROBLEMS_DIR "/pendulum-swingup-expr.toml").problem,
          {201, 201});
    default:
      return fuzzyq::with_uniform_grid(fuzzyq::builtin_definition("navigation-uniform").problem,
                                       {21, 21, 11, 11});
  }
}

void BM_sample_model(benchmark::State& state) {
  const fuzzyq::Problem p = problem(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  std::size_t rows = 0;
  for (auto _ : state) {
    fuzzyq::CompileOptions options;
    options.threads = threads;
    const auto s = fuzzyq::sample_model(p, options);
    rows = s.rows();
    benchmark::DoNotOptimize(s.next.data());
  }
  state.SetLabel(state.range(0) == 0   ? "pendulum, C++"
                 : state.range(0) == 1 ? "pendulum, expressions"
                                       : "navigation, C++ (Dormand-Prince)");
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["rows/s"] = benchmark::Counter(static_cast<double>(rows) * state.iterations(),
                                                benchmark::Counter::kIsRate);
  state.counters["rows/s/thread"] = benchmark::Counter(
      static_cast<double>(rows) * state.iterations() / threads, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_sample_model)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->ArgNames({"model", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

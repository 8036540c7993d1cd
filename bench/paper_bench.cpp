// SPDX-License-Identifier: MIT
// The paper's problem (section 6.1, 729 states x 9 actions): compile, one sweep of each kernel, and
// the whole experiment end to end. Run: build/bench/fuzzyq_bench_paper --benchmark_repetitions=10
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "random_theta.hpp"

namespace {

const fuzzyq::Problem& paper_problem() {
  static const fuzzyq::Problem p = fuzzyq::navigation_uniform_problem();
  return p;
}

const fuzzyq::TransitionTable& paper_table() {
  static const fuzzyq::TransitionTable t = fuzzyq::compile_transitions(paper_problem());
  return t;
}

void set_row_counters(benchmark::State& state, std::size_t rows) {
  state.counters["rows/s"] =
      benchmark::Counter(static_cast<double>(rows) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["ns/row"] =
      benchmark::Counter(static_cast<double>(rows) * static_cast<double>(state.iterations()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_compile(benchmark::State& state) {
  fuzzyq::CompileOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto t = fuzzyq::compile_transitions(paper_problem(), options);
    benchmark::DoNotOptimize(t.nonzeros());
  }
  set_row_counters(state, paper_table().rows());
}
BENCHMARK(BM_compile)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_jacobi_sweep(benchmark::State& state) {
  const auto& t = paper_table();
  fuzzyq::bench::AlignedVector theta = fuzzyq::bench::random_theta(t.rows()), next(t.rows());
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    arena.execute([&] {
      benchmark::DoNotOptimize(
          fuzzyq::kernels::jacobi_sweep(t.view(), t.actions(), 0.98, theta, next));
    });
  }
  set_row_counters(state, t.rows());
}
BENCHMARK(BM_jacobi_sweep)->Arg(1)->Arg(2)->UseRealTime();

void BM_gauss_seidel_sweep(benchmark::State& state) {
  const auto& t = paper_table();
  fuzzyq::bench::AlignedVector theta = fuzzyq::bench::random_theta(t.rows());
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        fuzzyq::kernels::gauss_seidel_sweep(t.view(), t.actions(), 0.98, theta));
  }
  set_row_counters(state, t.rows());
}
BENCHMARK(BM_gauss_seidel_sweep)->UseRealTime();

// Compile + parallel + serial over the CSR table, without writing files. fuzzyq_bench_solve's
// BM_paper_experiment times the same through compile_model's auto layout (the stencil), as
// `fuzzyq solve` runs it; through the CLI the two layouts differ by about 1% on this problem
// (docs/DESIGN.md, "Transition layouts").
void BM_paper_experiment(benchmark::State& state) {
  for (auto _ : state) {
    const auto t = fuzzyq::compile_transitions(paper_problem());
    const auto par = fuzzyq::solve(t, fuzzyq::Variant::parallel, {});
    const auto ser = fuzzyq::solve(t, fuzzyq::Variant::serial, {});
    if (par.iterations != 343 || ser.iterations != 339)
      state.SkipWithError("iteration counts changed");
  }
}
BENCHMARK(BM_paper_experiment)->Unit(benchmark::kMillisecond)->UseRealTime();

// The experiment as `fuzzyq solve --variant both` runs it: compile_model (the stencil), then the
// two variants side by side, one core each (solve_all).
void BM_paper_experiment_side_by_side(benchmark::State& state) {
  for (auto _ : state) {
    const auto m = fuzzyq::compile_model(paper_problem());
    const auto r = fuzzyq::solve_all(m, {fuzzyq::Variant::parallel, fuzzyq::Variant::serial}, {});
    if (r[0].iterations != 343 || r[1].iterations != 339)
      state.SkipWithError("iteration counts changed");
  }
}
BENCHMARK(BM_paper_experiment_side_by_side)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

// SPDX-License-Identifier: MIT
// The comparison users run: parallel vs serial iterations for every shipped problem on its own grid
// over gamma in {0.9, 0.95, 0.98, 0.99} and delta in {0.1, 0.01, 0.001}, from theta_0 = 0, the
// serial variant in both orders (the library's row order and the toolbox's). Counters carry the
// counts; bench/iteration_table.py prints them as the table of docs/PROBLEMS.md.
//   build/bench/fuzzyq_bench_iterations --benchmark_out=it.json && bench/iteration_table.py it.json
#include <benchmark/benchmark.h>
#include <memory>
#include <vector>

#include "fuzzyq/problems/registry.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace {

const double kGammas[] = {0.9, 0.95, 0.98, 0.99};
const double kDeltas[] = {0.1, 0.01, 0.001};

const fuzzyq::CompiledModel& table(std::size_t problem) {
  static const auto names = fuzzyq::problem_names();
  static std::vector<std::unique_ptr<fuzzyq::CompiledModel>> cache(names.size());
  if (!cache[problem]) {
    cache[problem] = std::make_unique<fuzzyq::CompiledModel>(
        fuzzyq::compile_model(fuzzyq::make_problem(names[problem])));
  }
  return *cache[problem];
}

void BM_iterations(benchmark::State& state) {
  const auto problem = static_cast<std::size_t>(state.range(0));
  fuzzyq::SolverOptions o{kGammas[state.range(1)], kDeltas[state.range(2)], 100000, 0};
  int par = 0, ser = 0, mat = 0;
  for (auto _ : state) {
    o.serial_order = fuzzyq::SerialOrder::c;
    par = fuzzyq::solve(table(problem), fuzzyq::Variant::parallel, o).iterations;
    ser = fuzzyq::solve(table(problem), fuzzyq::Variant::serial, o).iterations;
    o.serial_order = fuzzyq::SerialOrder::matlab;
    mat = fuzzyq::solve(table(problem), fuzzyq::Variant::serial, o).iterations;
  }
  state.SetLabel(fuzzyq::problem_names()[problem]);
  state.counters["gamma"] = o.gamma;
  state.counters["delta"] = o.delta;
  state.counters["parallel_iterations"] = par;
  state.counters["serial_iterations"] = ser;
  state.counters["serial_matlab_iterations"] = mat;
}

void args(benchmark::internal::Benchmark* b) {
  for (long p = 0; p < static_cast<long>(fuzzyq::problem_names().size()); ++p) {
    for (long g = 0; g < 4; ++g) {
      for (long d = 0; d < 3; ++d) b->Args({p, g, d});
    }
  }
}
BENCHMARK(BM_iterations)
    ->Apply(args)
    ->ArgNames({"problem", "gamma", "delta"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

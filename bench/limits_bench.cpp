// SPDX-License-Identifier: MIT
// The machine's limits as benchmarks of their own (see machine_limits.hpp).
#include <benchmark/benchmark.h>

#include "machine_limits.hpp"

namespace {

void BM_peak_fma(benchmark::State& state) {
  double rate = 0.0;
  for (auto _ : state) rate = fuzzyq::bench::measure_peak_fma(static_cast<int>(state.range(0)));
  state.counters["lane_fma/s"] = rate;
  // The sweep's floor: 16 corners x 9 actions = 144 lane FMAs per row.
  state.counters["fma_floor_ns_per_row"] = 144.0 / rate * 1e9;
}
BENCHMARK(BM_peak_fma)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_triad_bandwidth(benchmark::State& state) {
  double rate = 0.0;
  for (auto _ : state)
    rate = fuzzyq::bench::measure_triad_bandwidth(static_cast<int>(state.range(0)));
  state.counters["bytes/s"] = rate;
}
BENCHMARK(BM_triad_bandwidth)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

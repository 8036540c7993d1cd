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

void BM_l1_load_bandwidth(benchmark::State& state) {
  double rate = 0.0;
  for (auto _ : state)
    rate = fuzzyq::bench::measure_l1_load_bandwidth(static_cast<int>(state.range(0)));
  state.counters["bytes/s per thread"] = rate;
  // A split9 row reads 16 corner lines and 16 action-8 values: 1152 bytes of theta.
  state.counters["l1_floor_ns_per_row"] =
      1152.0 / (rate * static_cast<double>(state.range(0))) * 1e9;
}
BENCHMARK(BM_l1_load_bandwidth)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

// The split9 row with nothing but the corner work every row body has to do (machine_limits.hpp),
// timed on this machine. Args: threads, corners (8 or 16), action 8 (0 or 1), form (0: the kept
// body's broadcasts, 1: the interpolation tree, 2: the lines summed without weights).
void BM_row_floor(benchmark::State& state) {
  double ns = 0.0;
  for (auto _ : state) {
    ns = fuzzyq::bench::measure_row_floor(static_cast<int>(state.range(0)),
                                          static_cast<int>(state.range(1)), state.range(2) != 0,
                                          static_cast<fuzzyq::bench::FloorForm>(state.range(3)));
  }
  state.counters["ns_per_row"] = ns;
}
BENCHMARK(BM_row_floor)
    ->ArgNames({"threads", "corners", "action8", "form"})
    ->Args({1, 16, 1, 0})
    ->Args({2, 16, 1, 0})
    ->Args({1, 16, 0, 0})
    ->Args({2, 16, 0, 0})
    ->Args({1, 8, 1, 0})
    ->Args({2, 8, 1, 0})
    ->Args({1, 16, 1, 1})
    ->Args({2, 16, 1, 1})
    ->Args({1, 16, 0, 2})
    ->Args({2, 16, 0, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

// SPDX-License-Identifier: MIT
#include "machine_limits.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <vector>

namespace fuzzyq::bench {

namespace {
using v8d = double __attribute__((vector_size(64)));
using Clock = std::chrono::steady_clock;

// 12 independent accumulators cover the FMA latency (4 cycles) times two FMA pipes with room.
double fma_chains(long iterations, double seed) {
  v8d acc[12];
  for (int k = 0; k < 12; ++k) acc[k] = v8d{} + seed * (k + 1);
  const v8d mul = v8d{} + 0.999999, add = v8d{} + 1e-9;
  for (long i = 0; i < iterations; ++i) {
    for (auto& a : acc) a = a * mul + add;  // fused: this file is built with -ffp-contract=fast
  }
  double sum = 0.0;
  for (const auto& a : acc) {
    for (int l = 0; l < 8; ++l) sum += a[l];
  }
  return sum;
}
}  // namespace

double measure_peak_fma(int threads) {
  constexpr long kIterations = 20'000'000;
  std::atomic<double> sink{0.0};
  tbb::task_arena arena(threads);
  const auto start = Clock::now();
  arena.execute([&] {
    tbb::parallel_for(0, threads, [&](int t) {
      const double s = fma_chains(kIterations, 1.0 + t);
      double old = sink.load();
      while (!sink.compare_exchange_weak(old, old + s)) {
      }
    });
  });
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return sink.load() == 0.12345 ? 0.0 : 12.0 * 8.0 * kIterations * threads / seconds;
}

double measure_triad_bandwidth(int threads, std::size_t bytes) {
  const std::size_t n = bytes / sizeof(double);
  std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
  tbb::task_arena arena(threads);
  const auto triad = [&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) a[i] = b[i] + 3.0 * c[i];
                      });
  };
  arena.execute(triad);  // touch the pages once
  double best = 1e30;
  for (int rep = 0; rep < 5; ++rep) {
    const auto start = Clock::now();
    arena.execute(triad);
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
  }
  return 3.0 * static_cast<double>(bytes) / best;
}

}  // namespace fuzzyq::bench

// SPDX-License-Identifier: MIT
#include "machine_limits.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <vector>

// This file is compiled once per CPU target of the kernels, into a namespace of its own, so that
// the probes run the instructions the kernels run (machine_limits_dispatch.cpp picks the copy).
#include "target.hpp"  // kernels/src, after every other include

#include "stencil_split9.hpp"  // kernels/src: the body whose floor BM_row_floor measures

namespace fuzzyq::bench::FUZZYQ_KERNEL_TARGET {

namespace {
using v8d = double __attribute__((vector_size(64)));
using Clock = std::chrono::steady_clock;

// The FMA probe's registers: 8 lanes with AVX-512, else 4, so that its 12 accumulators and two
// constants stay in registers (16 of 4 lanes with AVX2; 12 of 8 lanes would spill there).
#if FUZZYQ_KERNEL_WIDE
constexpr int kFmaLanes = 8;
#else
constexpr int kFmaLanes = 4;
#endif
using vfma = double __attribute__((vector_size(8 * kFmaLanes)));

// 12 independent accumulators cover the FMA latency (4 cycles) times two FMA pipes with room.
double fma_chains(long iterations, double seed) {
  vfma acc[12];
  for (int k = 0; k < 12; ++k) acc[k] = vfma{} + seed * (k + 1);
  const vfma mul = vfma{} + 0.999999, add = vfma{} + 1e-9;
  for (long i = 0; i < iterations; ++i) {
    for (auto& a : acc) a = a * mul + add;  // fused: this file is built with -ffp-contract=fast
  }
  double sum = 0.0;
  for (const auto& a : acc) {
    for (int l = 0; l < kFmaLanes; ++l) sum += a[l];
  }
  return sum;
}

volatile double sink = 0.0;  // where the probes' results go, so that their work is kept

// Runs work(t) on threads t = 0 .. threads - 1 at once and returns the wall seconds. The values
// work returns are summed into a volatile, so that the work cannot be optimized away.
template <class Work>
double seconds_on_threads(int threads, const Work& work) {
  std::atomic<double> sum{0.0};
  tbb::task_arena arena(threads);
  const auto start = Clock::now();
  arena.execute([&] {
    tbb::parallel_for(0, threads, [&](int t) {
      const double s = work(t);
      double old = sum.load();
      while (!sum.compare_exchange_weak(old, old + s)) {
      }
    });
  });
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  sink = sum.load();
  return seconds;
}

// The skeleton below reduces, loads and broadcasts with the split9 body's own helpers, so that it
// stays the body's floor if they change.
using kernels::FUZZYQ_KERNEL_TARGET::detail::load8;
using kernels::FUZZYQ_KERNEL_TARGET::detail::splat8;
using kernels::FUZZYQ_KERNEL_TARGET::detail::transpose_reduce;

// The data of the row-floor skeleton: rings small enough to stay in L1 (20 KB in all).
struct FloorData {
  static constexpr int kRows = 64, kLines = 48;
  alignas(64) double lines[kLines * 8];   // theta lines (actions 0-7) of 48 states
  alignas(64) double last[kRows][16];     // per row: its 16 corners' action-8 values, gathered
  alignas(64) double weights[kRows][16];  // per row: its 16 corner weights
  FloorData() {
    for (int i = 0; i < kLines * 8; ++i) lines[i] = 0.01 * (i * 37 % 101);
    for (int r = 0; r < kRows; ++r) {
      for (int c = 0; c < 16; ++c) {
        last[r][c] = 0.01 * ((r * 16 + c) * 13 % 97);
        weights[r][c] = 1.0 / 16 + 1e-3 * (c - 8) + 1e-4 * r;
      }
    }
  }
};

// Sweeps the skeleton's rows of states [begin, end), 8 rows per state; returns a value that
// depends on every row so that nothing is optimized away.
template <int Corners, bool Action8, FloorForm Form>
double floor_states(const FloorData& d, std::size_t begin, std::size_t end, double* out) {
  constexpr int kSlot[8] = {0, 4, 2, 6, 1, 5, 3, 7};
  v8d change{};
  for (std::size_t i = begin; i != end; ++i) {
    v8d best[8], part[8];
    for (int j = 0; j < 8; ++j) {
      const std::size_t r = (9 * i + j) % FloorData::kRows;
      const double* base = d.lines + 8 * ((7 * r) % (FloorData::kLines - Corners));
      const double* w = d.weights[r];
      if constexpr (Form == FloorForm::tree) {
        // Sessions 1 and 2's form: one dimension at a time, a + f (b - a), 4 broadcasts a row
        // (w[0..3] stand for the row's fractions).
        v8d t[Corners];
        for (int c = 0; c < Corners; ++c) t[c] = load8(base + 8 * c);
        int level = 0;
        for (int n = Corners / 2; n >= 1; n /= 2, ++level) {
          const v8d f = splat8(w[level]);
          for (int k = 0; k < n; ++k) t[k] = f * (t[2 * k + 1] - t[2 * k]) + t[2 * k];
        }
        best[kSlot[j]] = t[0];
      } else if constexpr (Form == FloorForm::lines_only) {
        // No weights at all: the lines' plain sum, which no body can do with less.
        v8d acc[4] = {};
        for (int c = 0; c < Corners; ++c) acc[c % 4] = load8(base + 8 * c) + acc[c % 4];
        best[kSlot[j]] = (acc[0] + acc[1]) + (acc[2] + acc[3]);
      } else {
        // The kept body's form: each corner's line times its weight broadcast.
        v8d acc[4] = {};
        for (int c = 0; c < Corners; ++c)
          acc[c % 4] = splat8(w[c]) * load8(base + 8 * c) + acc[c % 4];
        best[kSlot[j]] = (acc[0] + acc[1]) + (acc[2] + acc[3]);
      }
      v8d p{};
      if constexpr (Action8) {
        for (int q = 0; q < Corners / 8; ++q) p = load8(w + 8 * q) * load8(d.last[r] + 8 * q) + p;
      }
      part[kSlot[j]] = p;
    }
    const v8d m = transpose_reduce(best, [](v8d a, v8d b) { return a > b ? a : b; });
    const v8d a8 = transpose_reduce(part, [](v8d a, v8d b) { return a + b; });
    const v8d value = 0.98 * (a8 > m ? a8 : m) + 1.0;
    change = change > value ? change : value;
    __builtin_memcpy(out + 8 * (i % 4096), &value, sizeof(value));
  }
  double c = 0.0;
  for (int l = 0; l < 8; ++l) c = std::max(c, change[l]);
  return c;
}

template <int Corners, bool Action8, FloorForm Form>
double row_floor(int threads) {
  constexpr std::size_t kStates = 741321;  // as the 41 x 41 x 21 x 21 grid: 8 timed rows each
  const FloorData data;
  std::vector<std::vector<double>> out(static_cast<std::size_t>(threads),
                                       std::vector<double>(8 * 4096));
  tbb::task_arena arena(threads);
  const auto sweep = [&] {
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, kStates, 512), 0.0,
        [&](const tbb::blocked_range<std::size_t>& range, double c) {
          const int slot = std::max(0, tbb::this_task_arena::current_thread_index());
          return std::max(
              c, floor_states<Corners, Action8, Form>(data, range.begin(), range.end(),
                                                      out[static_cast<std::size_t>(slot)].data()));
        },
        [](double a, double b) { return std::max(a, b); });
  };
  double best = 1e30, total = 0.0;
  for (int rep = 0; rep < 5; ++rep) {
    const auto start = Clock::now();
    arena.execute([&] { total += sweep(); });
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
  }
  sink = total;
  return best * 1e9 / (8.0 * kStates);
}
}  // namespace

double measure_row_floor(int threads, int corners, bool action8, FloorForm form) {
  if (form == FloorForm::tree) return row_floor<16, true, FloorForm::tree>(threads);
  if (form == FloorForm::lines_only) return row_floor<16, false, FloorForm::lines_only>(threads);
  constexpr FloorForm kB = FloorForm::broadcast;
  if (corners == 8)
    return action8 ? row_floor<8, true, kB>(threads) : row_floor<8, false, kB>(threads);
  return action8 ? row_floor<16, true, kB>(threads) : row_floor<16, false, kB>(threads);
}

double measure_l1_load_bandwidth(int threads) {
  constexpr int kVectors = 16 * 1024 / 64;  // 16 KB: in L1 (48 KB here) with room
  constexpr long kPasses = 500'000;
  const double seconds = seconds_on_threads(threads, [](int t) {
    const std::vector<v8d> buffer(kVectors, splat8(1.0 + t));
    v8d acc[8] = {};
    for (long pass = 0; pass < kPasses; ++pass) {
      for (int i = 0; i < kVectors; i += 8) {
        for (int k = 0; k < 8; ++k) acc[k] = acc[k] + buffer[static_cast<std::size_t>(i + k)];
      }
      asm volatile("" ::: "memory");  // the buffer is read again on every pass
    }
    double s = 0.0;
    for (const auto& a : acc) s += a[0];
    return s;
  });
  return 64.0 * kVectors * kPasses / seconds;
}

double measure_peak_fma(int threads) {
  constexpr long kIterations = 20'000'000;
  const double seconds =
      seconds_on_threads(threads, [](int t) { return fma_chains(kIterations, 1.0 + t); });
  return 12.0 * kFmaLanes * kIterations * threads / seconds;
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

}  // namespace fuzzyq::bench::FUZZYQ_KERNEL_TARGET

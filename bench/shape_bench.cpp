// SPDX-License-Identifier: MIT
// One sweep of every problem shape: M actions in {2, 3, 5, 9, 15, 25} and d state dimensions in
// {2, 4, 6}, about 5 M rows each, on stencil tables whose next states lie in a cell next to the
// state's own (as a smooth model's do). Counters: ns per row and ns per row x corner x action
// (2^d corners), the unit in which shapes compare; and the sweep's floors, measured in the same
// run: floor_bytes_ns (the bytes it must move at the triad bandwidth), floor_fma_ns (its
// multiply-adds at the FMA rate) and over_floor, the sweep's time over the larger. The stochastic
// shapes (BM_shape_expected): K = 5 disturbance nodes a row, their sweep's ns per row by its best
// body over K times the deterministic sweep's by its best (each by the row order in its preferred
// theta layout and by the cell order), timed in the same benchmark (over_deterministic: at most
// 1.3 is the goal).
//   build/bench/fuzzyq_bench_shapes --benchmark_repetitions=3 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>

#include "aligned_vector.hpp"
#include "fuzzyq/kernels/cell_table.hpp"
#include "fuzzyq/kernels/expected_stencil_view.hpp"
#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/stencil_table.hpp"
#include "machine_limits.hpp"
#include "random_theta.hpp"

namespace {

// About 5 M rows per table, or FUZZYQ_SHAPE_ROWS (to see a shape's sweep from the caches).
double table_rows() {
  const char* env = std::getenv("FUZZYQ_SHAPE_ROWS");
  return env != nullptr ? std::atof(env) : 5e6;
}

// The centers per dimension of a shape's table of about table_rows() rows.
std::size_t centers(std::size_t dims, std::size_t actions) {
  return static_cast<std::size_t>(
      std::max(3.0, std::round(std::pow(table_rows() / static_cast<double>(actions),
                                        1.0 / static_cast<double>(dims)))));
}

// A local stencil table of `dims` dimensions, n centers each (centers() by default), M actions.
std::unique_ptr<fuzzyq::StencilTable> local_table(std::size_t dims, std::size_t actions,
                                                  std::size_t n = 0,
                                                  std::uint64_t seed = 20261215) {
  if (n == 0) n = centers(dims, actions);
  std::vector<std::int64_t> strides(dims);
  std::size_t states = 1;
  for (std::size_t k = dims; k-- > 0;) {
    strides[k] = static_cast<std::int64_t>(states);
    states *= n;
  }
  const std::size_t rows = states * actions;
  std::vector<std::int32_t> base(rows);
  std::vector<double> frac(rows * dims), reward(rows);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> shift(-1, 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t i = 0; i < states; ++i) {
    for (std::size_t j = 0; j < actions; ++j) {
      const std::size_t r = i * actions + j;
      std::int64_t b = 0;
      for (std::size_t k = 0; k < dims; ++k) {
        const auto own = static_cast<std::int64_t>((i / static_cast<std::size_t>(strides[k])) % n);
        const std::int64_t cell =
            std::clamp<std::int64_t>(own + shift(rng), 0, static_cast<std::int64_t>(n) - 2);
        b += cell * strides[k];
        frac[r * dims + k] = unit(rng);
      }
      base[r] = static_cast<std::int32_t>(b);
      reward[r] = unit(rng) < 0.01 ? 1.0 : 0.0;
    }
  }
  return std::make_unique<fuzzyq::StencilTable>(states, actions, std::move(strides),
                                                std::move(base), std::move(frac), std::move(reward),
                                                std::vector<std::uint8_t>{});
}

// One table at a time stays in memory.
const fuzzyq::StencilTable& table(std::size_t dims, std::size_t actions) {
  static std::pair<std::size_t, std::size_t> key{0, 0};
  static std::unique_ptr<fuzzyq::StencilTable> t;
  if (!t || key != std::make_pair(dims, actions)) {
    t.reset();
    t = local_table(dims, actions);
    key = {dims, actions};
  }
  return *t;
}

void counters(benchmark::State& state, const fuzzyq::StencilTable& t) {
  const double rows = static_cast<double>(t.rows()) * static_cast<double>(state.iterations());
  const double units =
      rows * static_cast<double>(std::size_t{1} << t.dims()) * static_cast<double>(t.actions());
  state.counters["rows"] = static_cast<double>(t.rows());
  state.counters["ns_per_row"] =
      benchmark::Counter(rows * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["ns_per_corner_action"] =
      benchmark::Counter(units * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// This machine's limits on `threads` threads, measured once per run (machine_limits.hpp): the
// triad's bytes per second and the lane multiply-adds per second.
struct Limits {
  double bytes_per_second;
  double fma_per_second;
};
const Limits& limits(int threads) {
  static std::map<int, Limits> known;
  auto it = known.find(threads);
  if (it == known.end()) {
    it = known
             .emplace(threads, Limits{fuzzyq::bench::measure_triad_bandwidth(threads),
                                      fuzzyq::bench::measure_peak_fma(threads)})
             .first;
  }
  return it->second;
}

// The sweep's floors beside its time: the bytes it must move (the stencil table's row, theta
// read and theta written, 8 bytes each) at the triad bandwidth, its corner x action multiply-adds
// at the FMA rate, and the sweep's time over the larger of the two. `seconds`: the timed sweeps'
// wall time.
void floors(benchmark::State& state, const fuzzyq::StencilTable& t, int threads, double seconds) {
  const Limits& l = limits(threads);
  const auto dims = static_cast<double>(t.dims());
  const double table_bytes = 4.0 + 8.0 * dims + 8.0 + (t.view().terminal.empty() ? 0.0 : 1.0);
  const double bytes_ns = (table_bytes + 16.0) / l.bytes_per_second * 1e9;
  const double terms =
      static_cast<double>(std::size_t{1} << t.dims()) * static_cast<double>(t.actions());
  const double fma_ns = terms / l.fma_per_second * 1e9;
  const double ns =
      seconds * 1e9 / (static_cast<double>(t.rows()) * static_cast<double>(state.iterations()));
  state.counters["floor_bytes_ns"] = bytes_ns;
  state.counters["floor_fma_ns"] = fma_ns;
  state.counters["over_floor"] = ns / std::max(bytes_ns, fma_ns);
}

using Clock = std::chrono::steady_clock;
double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void BM_shape_jacobi(benchmark::State& state) {
  const auto dims = static_cast<std::size_t>(state.range(0));
  const auto actions = static_cast<std::size_t>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  const auto& t = table(dims, actions);
  const auto layout = state.range(3) != 0
                          ? fuzzyq::kernels::preferred_theta_layout(t.view(), actions)
                          : fuzzyq::kernels::ThetaLayout::row_major;
  auto theta = fuzzyq::bench::random_theta(t.rows());
  fuzzyq::bench::AlignedVector next(t.rows());
  tbb::task_arena arena(threads);
  limits(threads);
  const auto start = Clock::now();
  for (auto _ : state) {
    arena.execute([&] {
      benchmark::DoNotOptimize(
          fuzzyq::kernels::jacobi_sweep(t.view(), actions, 0.98, theta, next, layout));
    });
  }
  const double seconds = since(start);
  counters(state, t);
  floors(state, t, threads, seconds);
}

// The same sweep over the table's cell-major form (built once per table, not timed).
void BM_shape_jacobi_cells(benchmark::State& state) {
  const auto dims = static_cast<std::size_t>(state.range(0));
  const auto actions = static_cast<std::size_t>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  const auto& t = table(dims, actions);
  tbb::task_arena arena(threads);
  const auto cells =
      arena.execute([&] { return fuzzyq::kernels::build_cell_table(t.view(), actions); });
  auto theta = fuzzyq::bench::random_theta(t.rows());
  fuzzyq::bench::AlignedVector next(t.rows());
  limits(threads);
  const auto start = Clock::now();
  for (auto _ : state) {
    arena.execute(
        [&] { benchmark::DoNotOptimize(fuzzyq::kernels::jacobi_sweep(cells, 0.98, theta, next)); });
  }
  const double seconds = since(start);
  counters(state, t);
  floors(state, t, threads, seconds);
  state.counters["rows_per_group"] = cells.rows_per_group();
}

void BM_shape_gauss_seidel(benchmark::State& state) {
  const auto dims = static_cast<std::size_t>(state.range(0));
  const auto actions = static_cast<std::size_t>(state.range(1));
  const auto& t = table(dims, actions);
  const auto layout = fuzzyq::kernels::preferred_theta_layout(t.view(), actions);
  auto theta = fuzzyq::bench::random_theta(t.rows());
  limits(1);
  const auto start = Clock::now();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        fuzzyq::kernels::gauss_seidel_sweep(t.view(), actions, 0.98, theta, layout));
  }
  const double seconds = since(start);
  counters(state, t);
  floors(state, t, 1, seconds);
}

// A stochastic table's sub-rows, node-major: K local tables of the same states (about
// table_rows() sub-rows in all), node s's sub-row of state i near state i as a smooth model's.
std::unique_ptr<fuzzyq::StencilTable> stochastic_sub_rows(std::size_t dims, std::size_t actions,
                                                          std::size_t samples) {
  const std::size_t n = centers(dims, actions * samples);
  std::vector<std::int32_t> base;
  std::vector<double> frac, reward;
  std::vector<std::int64_t> strides;
  std::size_t states = 0;
  for (std::size_t s = 0; s < samples; ++s) {
    const auto node = local_table(dims, actions, n, 20261215 + s);
    const auto v = node->view();
    base.insert(base.end(), v.base.begin(), v.base.end());
    frac.insert(frac.end(), v.frac.begin(), v.frac.end());
    reward.insert(reward.end(), v.reward.begin(), v.reward.end());
    strides.assign(v.strides.begin(), v.strides.end());
    states = node->states();
  }
  return std::make_unique<fuzzyq::StencilTable>(states, actions * samples, std::move(strides),
                                                std::move(base), std::move(frac), std::move(reward),
                                                std::vector<std::uint8_t>{});
}

// The median of 3 timed calls of `sweep`, in ns per row of `rows`.
template <class Sweep>
double median_ns(std::size_t rows, const Sweep& sweep) {
  std::vector<double> ns;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = Clock::now();
    sweep();
    ns.push_back(since(t0) * 1e9 / static_cast<double>(rows));
  }
  std::sort(ns.begin(), ns.end());
  return ns[1];
}

// One Jacobi sweep of a stochastic table of K nodes a row (the sub-rows a local table's, K times
// the columns) by each body the engine has for it, and the deterministic table of the same shape
// and sub-row count by each of its own: the row order in its preferred theta layout (split9 where
// it fits) and the cell order. The deterministic table has the stochastic one's states, so each of
// its sweeps is one node's over the same theta. over_deterministic compares the best of each.
void BM_shape_expected(benchmark::State& state) {
  const auto dims = static_cast<std::size_t>(state.range(0));
  const auto actions = static_cast<std::size_t>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  constexpr std::size_t kSamples = 5;
  const auto sub = stochastic_sub_rows(dims, actions, kSamples);
  std::vector<double> p(kSamples, 1.0 / kSamples);
  const fuzzyq::kernels::ExpectedStencilView view{sub->view(), p};
  const std::size_t rows = view.rows();
  const auto layout = fuzzyq::kernels::preferred_theta_layout(view.sub, actions);
  auto theta = fuzzyq::bench::random_theta(rows);
  fuzzyq::bench::AlignedVector next(rows);
  tbb::task_arena arena(threads);
  const auto start = Clock::now();
  for (auto _ : state) {
    arena.execute([&] {
      benchmark::DoNotOptimize(
          fuzzyq::kernels::jacobi_sweep(view, actions, 0.98, theta, next, layout));
    });
  }
  const double seconds = since(start);
  const double ns = seconds * 1e9 / (static_cast<double>(rows) * state.iterations());
  const double cells_ns = [&] {
    const auto cells =
        arena.execute([&] { return fuzzyq::kernels::build_cell_table(view, actions); });
    return median_ns(rows, [&] {
      arena.execute([&] {
        benchmark::DoNotOptimize(fuzzyq::kernels::jacobi_sweep(cells, 0.98, theta, next));
      });
    });
  }();
  // The deterministic table over the same states (the same theta), one node's rows.
  const auto det_table = local_table(dims, actions, centers(dims, actions * kSamples));
  const auto& det = *det_table;
  auto det_theta = fuzzyq::bench::random_theta(det.rows());
  fuzzyq::bench::AlignedVector det_next(det.rows());
  const auto det_layout = fuzzyq::kernels::preferred_theta_layout(det.view(), actions);
  const double det_ns = median_ns(det.rows(), [&] {
    arena.execute([&] {
      benchmark::DoNotOptimize(fuzzyq::kernels::jacobi_sweep(det.view(), actions, 0.98, det_theta,
                                                             det_next, det_layout));
    });
  });
  const double det_cells_ns = [&] {
    const auto cells =
        arena.execute([&] { return fuzzyq::kernels::build_cell_table(det.view(), actions); });
    return median_ns(det.rows(), [&] {
      arena.execute([&] {
        benchmark::DoNotOptimize(fuzzyq::kernels::jacobi_sweep(cells, 0.98, det_theta, det_next));
      });
    });
  }();
  state.counters["samples"] = kSamples;
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["ns_per_row"] = ns;
  state.counters["cells_ns_per_row"] = cells_ns;
  state.counters["ns_per_sub_row"] = std::min(ns, cells_ns) / kSamples;
  state.counters["deterministic_ns_per_row"] = det_ns;
  state.counters["deterministic_cells_ns_per_row"] = det_cells_ns;
  state.counters["over_deterministic"] =
      std::min(ns, cells_ns) / (kSamples * std::min(det_ns, det_cells_ns));
  // Table bytes per sub-row: a deterministic row's, the probabilities shared.
  state.counters["bytes_per_sub_row"] =
      static_cast<double>(sub->bytes() + p.size() * sizeof(double)) /
      static_cast<double>(sub->rows());
}

void shapes(benchmark::internal::Benchmark* b, bool threads, bool layout = true) {
  for (long d : {2, 4, 6}) {
    for (long m : {2, 3, 5, 9, 15, 25}) {
      if (threads) {
        for (long t : {1, 2}) {
          if (layout) {
            b->Args({d, m, t, 1});
          } else {
            b->Args({d, m, t});
          }
        }
      } else {
        b->Args({d, m});
      }
    }
  }
}

BENCHMARK(BM_shape_jacobi)
    ->Apply([](auto* b) {
      shapes(b, true);
      for (long d : {4, 6}) b->Args({d, 9, 2, 0});
    }) -> ArgNames({"d", "M", "threads", "split9"}) -> Unit(benchmark::kMillisecond)
        -> UseRealTime();
BENCHMARK(BM_shape_jacobi_cells)
    ->Apply([](auto* b) { shapes(b, true, false); }) -> ArgNames({"d", "M", "threads"})
        -> Unit(benchmark::kMillisecond) -> UseRealTime();
BENCHMARK(BM_shape_expected)
    ->Apply([](auto* b) {
      for (long d : {2, 4, 6})
        for (long m : {2, 3, 5, 9, 15, 25}) b->Args({d, m, 2});
    }) -> ArgNames({"d", "M", "threads"}) -> Unit(benchmark::kMillisecond) -> UseRealTime();
BENCHMARK(BM_shape_gauss_seidel)
    ->Apply([](auto* b) { shapes(b, false); }) -> ArgNames({"d", "M"})
        -> Unit(benchmark::kMillisecond) -> UseRealTime();

}  // namespace

// SPDX-License-Identifier: MIT
#include "fuzzyq/transition_compiler.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/kernels/huge_pages.hpp"
#include "fuzzyq/log.hpp"
#include "thread_arena.hpp"

namespace fuzzyq {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kGrain = 1024;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double mib(std::size_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

// Runs body(range) over blocks of the rows in parallel on `threads` threads.
template <class Body>
void parallel_rows(int threads, std::size_t rows, const Body& body, std::size_t grain = kGrain) {
  detail::run_with_threads(threads, [&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, grain),
                      [&](const tbb::blocked_range<std::size_t>& range) { body(range); });
  });
}

// A table holds every state's rows: samples of a state range (a distributed solve's) cannot make
// one.
void require_whole(const ModelSamples& s, const ProductPartition& part) {
  if (s.first_state != 0 || s.states != part.size()) {
    throw std::invalid_argument(
        fmt::format("a table needs the samples of all {} states, not of states [{}, {})",
                    part.size(), s.first_state, s.first_state + s.states));
  }
}

// Refuses a model whose declared bound on |reward| is below a reward it returned (the largest,
// `largest`, at sample row `row` counted from `first_state`): evaluation sets its horizon from the
// bound, so an understated one cuts returns short without a word. A relative slack of 1e-12 lets a
// bound computed by a formula differ from the reward in the last bits.
void check_reward_bound(const Problem& problem, const ModelSamples& s, double largest,
                        std::size_t row) {
  const double bound = problem.model->max_abs_reward();
  if (largest <= bound * (1.0 + 1e-12)) return;
  const std::size_t state = s.state_of(row), action = s.action_of(row);
  std::vector<double> x(problem.partition.dims()), u(problem.actions.dims());
  problem.partition.center(state, x);
  problem.actions.action(action, u);
  throw InputError(fmt::format(
      "model '{}' declares max_abs_reward = {}, but |reward| reaches {} at state {} (center "
      "[{}]) with action {} ([{}]){}, the largest over the compiled samples: max_abs_reward bounds "
      "|reward| everywhere, and evaluation sets its horizon from it; declare at least {}",
      problem.name, bound, largest, state, fmt::join(x, ", "), action, fmt::join(u, ", "),
      s.samples > 1 ? fmt::format(" at disturbance node {}", s.node_of(row)) : std::string(),
      largest));
}

// One step_batch call for rows [begin, begin + reward.size()) counted from first_state. A model
// that refuses its input (a Python model whose function raised or returned the wrong shape) throws
// InputError about the block; the message gains the rows, states and first center it was given.
void step_block(const Problem& problem, const ModelSamples& s, std::size_t begin,
                std::span<const double> x, std::span<const double> u, std::span<const double> w,
                std::span<double> next, std::span<double> reward,
                std::span<std::uint8_t> terminal) {
  try {
    if (w.empty()) {
      problem.model->step_batch(x, u, next, reward, terminal);
    } else {
      problem.model->step_batch_disturbed(x, u, w, next, reward, terminal);
    }
  } catch (const InputError& e) {
    const std::size_t n = reward.size();
    throw InputError(fmt::format(
        "model '{}' failed on the {} samples of rows {} to {} (states {} to {}; the first is "
        "center [{}] with action {}): {}",
        problem.name, n, begin, begin + n - 1, s.state_of(begin), s.state_of(begin + n - 1),
        fmt::join(x.first(problem.partition.dims()), ", "), s.action_of(begin), e.what()));
  }
}

}  // namespace

ModelSamples sample_model(const Problem& problem, const CompileOptions& options) {
  return sample_model(problem, options, 0, problem.partition.size());
}

ModelSamples sample_model(const Problem& problem, const CompileOptions& options,
                          std::size_t first_state, std::size_t end_state) {
  validate(problem);
  const Model& model = *problem.model;
  const ProductPartition& part = problem.partition;
  if (first_state > end_state || end_state > part.size()) {
    throw std::invalid_argument(
        fmt::format("states [{}, {}) are not within the {} of the partition", first_state,
                    end_state, part.size()));
  }
  ModelSamples s;
  s.first_state = first_state;
  s.states = end_state - first_state;
  s.actions = problem.actions.size();
  s.dims = part.dims();
  // A stochastic model's rows are K sub-rows, one per node of its disturbances; one node (every
  // disturbance of zero spread) is the deterministic table at that node.
  const NoiseNodes nodes = noise_nodes(model.noise());
  const std::size_t dw = nodes.dims;
  if (nodes.count() > 1) {
    s.samples = nodes.count();
    s.probability = nodes.probability;
  }
  const std::size_t rows = s.states * s.actions * s.samples;
  const std::size_t d = s.dims;
  kernels::resize_on_huge_pages(s.next, rows * d);
  kernels::resize_on_huge_pages(s.reward, rows);
  kernels::resize_on_huge_pages(s.terminal, rows);

  const auto start = Clock::now();
  // Progress from whichever worker finishes a block, at most twice a second, one at a time.
  std::atomic<std::size_t> done{0};
  std::mutex report_mutex;
  double last_report = 0.0;
  const auto report = [&](std::size_t rows_done) {
    if (!options.on_progress) return;
    const std::unique_lock lock(report_mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;
    const double now = seconds_since(start);
    if (now - last_report < 0.5) return;
    last_report = now;
    options.on_progress({rows_done, rows, now});
  };

  // The largest |reward| seen and its row, for the check of the model's declared bound below;
  // the next states outside the bounds, for report_out_of_bounds.
  std::mutex largest_mutex;
  double largest = -1.0;
  std::size_t largest_row = 0;
  const Box box = model.state_bounds();
  std::vector<std::uint8_t> clamped(d);
  for (std::size_t k = 0; k < d; ++k) clamped[k] = part.dim(k).is_periodic() ? 0 : 1;
  // The model is called once per block of at most batch_size() rows, over the centers and
  // actions of the block laid out as rows; the TBB ranges are at least that long, so a model of
  // expensive calls gets its whole batches.
  const std::size_t batch = std::max<std::size_t>(1, model.batch_size());
  const std::size_t du = problem.actions.dims();
  parallel_rows(
      options.threads, rows,
      [&](const tbb::blocked_range<std::size_t>& range) {
        const std::size_t most = std::min(batch, range.size());
        std::vector<double> x(most * d), u(most * du), w(most * dw);
        double block_largest = -1.0;
        std::size_t block_row = 0;
        BoundsCount block_bounds;
        for (std::size_t begin = range.begin(); begin < range.end(); begin += batch) {
          if (options.stop_requested && options.stop_requested()) {
            throw Cancelled(fmt::format("the compile of '{}' was asked to stop", problem.name));
          }
          const std::size_t n = std::min(batch, range.end() - begin);
          for (std::size_t i = 0; i < n; ++i) {
            const std::size_t r = begin + i;
            part.center(s.state_of(r), std::span<double>(x.data() + i * d, d));
            problem.actions.action(s.action_of(r), std::span<double>(u.data() + i * du, du));
            std::copy_n(nodes.w.data() + s.node_of(r) * dw, dw, w.data() + i * dw);
          }
          step_block(problem, s, begin, std::span<const double>(x.data(), n * d),
                     std::span<const double>(u.data(), n * du),
                     std::span<const double>(w.data(), n * dw),
                     std::span<double>(s.next.data() + begin * d, n * d),
                     std::span<double>(s.reward.data() + begin, n),
                     std::span<std::uint8_t>(s.terminal.data() + begin, n));
          for (std::size_t r = begin; r != begin + n; ++r) {
            const std::span<const double> next(s.next.data() + r * d, d);
            if (!std::all_of(next.begin(), next.end(), [](double v) { return std::isfinite(v); }) ||
                !std::isfinite(s.reward[r])) {
              const std::span<const double> xr(x.data() + (r - begin) * d, d);
              const std::span<const double> ur(u.data() + (r - begin) * du, du);
              throw InputError(fmt::format(
                  "model '{}' returned next state [{}] and reward {} for state {} (center [{}]) "
                  "and action {} ([{}]){}",
                  problem.name, fmt::join(next, ", "), s.reward[r], s.state_of(r),
                  fmt::join(xr, ", "), s.action_of(r), fmt::join(ur, ", "),
                  dw == 0 ? std::string()
                          : fmt::format(
                                " under the disturbance [{}]",
                                fmt::join(std::span<const double>(w.data() + (r - begin) * dw, dw),
                                          ", "))));
            }
            if (std::abs(s.reward[r]) > block_largest) {
              block_largest = std::abs(s.reward[r]);
              block_row = r;
            }
            if (s.terminal[r] != 0) continue;
            ++block_bounds.checked;
            for (std::size_t k = 0; k < d; ++k) {
              if (clamped[k] != 0 && (next[k] < box.lower[k] || next[k] > box.upper[k])) {
                if (block_bounds.outside++ == 0) {
                  block_bounds.first_row = r;
                  block_bounds.first_dim = k;
                }
                break;
              }
            }
          }
        }
        {
          const std::lock_guard lock(largest_mutex);
          // The lowest row among equals, so that the message does not depend on the threads.
          if (block_largest > largest || (block_largest == largest && block_row < largest_row)) {
            largest = block_largest;
            largest_row = block_row;
          }
          if (block_bounds.outside > 0 &&
              (s.bounds.outside == 0 || block_bounds.first_row < s.bounds.first_row)) {
            s.bounds.first_row = block_bounds.first_row;
            s.bounds.first_dim = block_bounds.first_dim;
          }
          s.bounds.outside += block_bounds.outside;
          s.bounds.checked += block_bounds.checked;
        }
        report(done.fetch_add(range.size()) + range.size());
      },
      std::max(kGrain, batch));
  check_reward_bound(problem, s, largest, largest_row);
  s.any_terminal =
      std::any_of(s.terminal.begin(), s.terminal.end(), [](std::uint8_t t) { return t != 0; });
  if (options.on_progress) options.on_progress({rows, rows, seconds_since(start)});
  return s;
}

std::string first_out_of_bounds(const Problem& problem, const ModelSamples& s) {
  if (s.bounds.outside == 0) return {};
  const std::size_t r = s.bounds.first_row, k = s.bounds.first_dim, d = s.dims;
  const std::size_t state = s.state_of(r);
  std::vector<double> x(d), u(problem.actions.dims());
  problem.partition.center(state, x);
  problem.actions.action(s.action_of(r), u);
  const Box box = problem.model->state_bounds();
  const double v = s.next[r * d + k];
  const std::string name = problem.model->state_names()[k];
  return fmt::format(
      "state {} (center [{}]) under action {} ([{}]) goes to [{}], whose {} = {} is "
      "{} its bound {}",
      state, fmt::join(x, ", "), s.action_of(r), fmt::join(u, ", "),
      fmt::join(std::span<const double>(s.next.data() + r * d, d), ", "), name, v,
      v < box.lower[k] ? "below" : "above", v < box.lower[k] ? box.lower[k] : box.upper[k]);
}

void report_out_of_bounds(const Problem& problem, const ModelSamples& s,
                          const CompileOptions& options) {
  report_out_of_bounds(problem, s.bounds, first_out_of_bounds(problem, s), options);
}

void report_out_of_bounds(const Problem& problem, const BoundsCount& count,
                          const std::string& first, const CompileOptions& options) {
  const OutOfBounds policy = options.strict_bounds ? OutOfBounds::error : problem.out_of_bounds;
  if (count.outside == 0 || policy == OutOfBounds::ignore) return;
  const std::string what = fmt::format(
      "model '{}': {} of {} next states ({:.1f}%) lie outside the state bounds, where the "
      "partition saturates them at its outer centres; the first: {}. Wrap a periodic dimension, "
      "clip in the model, or widen the bounds; out_of_bounds = \"ignore\" if the saturation is "
      "meant",
      problem.name, count.outside, count.checked,
      100.0 * static_cast<double>(count.outside) / static_cast<double>(count.checked), first);
  if (policy == OutOfBounds::error) throw InputError(what);
  if (options.on_warning) {
    options.on_warning(what);
  } else {
    logger()->warn("{}", what);
  }
}

template <class Weight>
CsrTable<Weight> build_csr(const ModelSamples& s, const ProductPartition& part, int threads) {
  require_whole(s, part);
  if (s.samples > 1) {
    throw std::invalid_argument(fmt::format(
        "a stochastic model's {} disturbance nodes a row are compiled in the stencil layout only, "
        "not CSR",
        s.samples));
  }
  const std::size_t rows = s.rows();
  const std::size_t d = s.dims;
  const std::size_t width = part.max_nonzeros();
  const auto next_of = [&](std::size_t r) {
    return std::span<const double>(s.next.data() + r * d, d);
  };

  // Pass 1 counts each row's nonzeros, pass 2 writes them in place. membership() uses its whole 2^d
  // buffer while it works, so it writes to scratch and only the row's own entries are copied out.
  std::vector<std::uint64_t> row_ptr(rows + 1, 0);
  parallel_rows(threads, rows, [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<std::int32_t> idx(width);
    std::vector<double> deg(width);
    for (std::size_t r = range.begin(); r != range.end(); ++r) {
      row_ptr[r + 1] = part.membership(next_of(r), idx, deg);
    }
  });
  for (std::size_t r = 0; r < rows; ++r) row_ptr[r + 1] += row_ptr[r];
  std::vector<std::int32_t> col;
  std::vector<Weight> weight;
  kernels::resize_on_huge_pages(col, row_ptr[rows]);
  kernels::resize_on_huge_pages(weight, row_ptr[rows]);
  parallel_rows(threads, rows, [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<std::int32_t> idx(width);
    std::vector<double> deg(width);
    for (std::size_t r = range.begin(); r != range.end(); ++r) {
      const std::size_t n = part.membership(next_of(r), idx, deg);
      const auto at = static_cast<std::ptrdiff_t>(row_ptr[r]);
      std::copy_n(idx.begin(), n, col.begin() + at);
      std::transform(deg.begin(), deg.begin() + static_cast<std::ptrdiff_t>(n), weight.begin() + at,
                     [](double v) { return static_cast<Weight>(v); });
    }
  });
  return CsrTable<Weight>(s.states, s.actions, std::move(row_ptr), std::move(col),
                          std::move(weight), s.reward, s.terminal);
}

template CsrTable<double> build_csr<double>(const ModelSamples&, const ProductPartition&, int);
template CsrTable<float> build_csr<float>(const ModelSamples&, const ProductPartition&, int);

StencilTable build_stencil(const ModelSamples& s, const ProductPartition& part, int threads) {
  require_whole(s, part);
  const std::size_t d = s.dims;
  if (d > kernels::kMaxStencilDims) {
    throw std::invalid_argument(fmt::format(
        "the stencil layout supports at most {} dimensions, got {}", kernels::kMaxStencilDims, d));
  }
  const std::size_t rows = s.rows();
  auto [strides, wrap_strides] = stencil_strides(part);
  const bool periodic = !wrap_strides.empty();
  std::vector<std::int32_t> base;
  std::vector<double> frac;
  kernels::resize_on_huge_pages(base, rows);
  kernels::resize_on_huge_pages(frac, rows * d);
  std::vector<std::uint8_t> wrap(periodic ? rows : 0);
  std::atomic<bool> any_wrap{false};
  parallel_rows(threads, rows, [&](const tbb::blocked_range<std::size_t>& range) {
    bool wrapped = false;
    for (std::size_t r = range.begin(); r != range.end(); ++r) {
      const auto cell = part.cell(std::span<const double>(s.next.data() + r * d, d),
                                  std::span<double>(frac.data() + r * d, d));
      base[r] = static_cast<std::int32_t>(cell.base);
      if (periodic) wrap[r] = static_cast<std::uint8_t>(cell.wrap);
      wrapped = wrapped || cell.wrap != 0;
    }
    if (wrapped) any_wrap = true;
  });
  if (!any_wrap) wrap.clear();
  // A stochastic model's sub-rows, node-major, sized as actions x nodes columns: build_stochastic.
  return StencilTable(s.states, s.actions * s.samples, std::move(strides), std::move(base),
                      std::move(frac), s.reward,
                      s.any_terminal ? s.terminal : std::vector<std::uint8_t>{},
                      std::move(wrap_strides), std::move(wrap));
}

StochasticTable build_stochastic(const ModelSamples& s, const ProductPartition& part, int threads) {
  if (s.samples < 2) {
    throw std::invalid_argument(
        "build_stochastic: the samples have one disturbance node a row, a deterministic table");
  }
  return StochasticTable(s.actions, build_stencil(s, part, threads), s.probability);
}

Layout auto_layout(const Problem& problem) {
  return problem.partition.dims() <= kernels::kMaxStencilDims ? Layout::stencil : Layout::csr;
}

MemoryEstimate estimate_memory(const Problem& problem, Layout layout) {
  // A stochastic model's sub-rows cost what rows do.
  const std::size_t rows = problem.partition.size() * problem.actions.size() *
                           std::max<std::size_t>(1, noise_nodes(problem.model->noise()).count());
  const std::size_t d = problem.partition.dims();
  const std::size_t per_row_common = sizeof(double) + 1;  // reward, terminal flag
  std::size_t table = 0;
  switch (layout) {
    case Layout::csr:
    case Layout::csr_float: {
      const std::size_t w = layout == Layout::csr ? sizeof(double) : sizeof(float);
      table = rows * (per_row_common + sizeof(std::uint64_t) +
                      problem.partition.max_nonzeros() * (sizeof(std::int32_t) + w));
      break;
    }
    case Layout::stencil:
      table = rows * (per_row_common + sizeof(std::int32_t) + d * sizeof(double) + 1);
      break;
  }
  const std::size_t samples = rows * (d * sizeof(double) + per_row_common);
  return {table, table + samples};
}

CompiledModel compile_model(const Problem& problem, const CompileOptions& options) {
  const Layout layout = options.layout.value_or(auto_layout(problem));
  const std::size_t rows = problem.partition.size() * problem.actions.size();
  const std::size_t nodes = noise_nodes(problem.model->noise()).count();
  if (nodes > 1 && layout != Layout::stencil) {
    throw InputError(fmt::format(
        "model '{}' has {} disturbance nodes a row, which compile in the stencil layout only, not "
        "{}{}",
        problem.name, nodes, to_string(layout),
        problem.partition.dims() > kernels::kMaxStencilDims
            ? fmt::format(" (its {} dimensions are above the stencil's {})",
                          problem.partition.dims(), kernels::kMaxStencilDims)
            : std::string()));
  }
  const MemoryEstimate mem = estimate_memory(problem, layout);
  logger()->info(
      "compiling {}: {} states x {} actions = {} rows{}, layout {}, at most {:.1f} MiB ({:.1f} "
      "MiB peak while compiling)",
      problem.name, problem.partition.size(), problem.actions.size(), rows,
      nodes > 1 ? fmt::format(" of {} disturbance nodes each", nodes) : std::string(),
      to_string(layout), mib(mem.table_bytes), mib(mem.peak_bytes));
  const auto start = Clock::now();
  const ModelSamples samples = sample_model(problem, options);
  report_out_of_bounds(problem, samples, options);
  const double model_s = seconds_since(start);
  const GridShape shape = grid_shape(problem);
  CompiledModel compiled = [&]() -> CompiledModel {
    switch (layout) {
      case Layout::csr:
        return CompiledModel(build_csr<double>(samples, problem.partition, options.threads), shape);
      case Layout::csr_float:
        return CompiledModel(build_csr<float>(samples, problem.partition, options.threads), shape);
      case Layout::stencil:
        break;
    }
    if (samples.samples > 1) {
      return CompiledModel(build_stochastic(samples, problem.partition, options.threads), shape);
    }
    return CompiledModel(build_stencil(samples, problem.partition, options.threads), shape);
  }();
  logger()->info(
      "compiled {} rows into {:.1f} MiB ({:.1f} bytes per row) in {:.3f} s ({:.3f} s in the "
      "model)",
      rows, mib(compiled.bytes()),
      static_cast<double>(compiled.bytes()) / static_cast<double>(rows), seconds_since(start),
      model_s);
  return compiled;
}

TransitionTable compile_transitions(const Problem& problem, const CompileOptions& options) {
  const ModelSamples samples = sample_model(problem, options);
  report_out_of_bounds(problem, samples, options);
  return build_csr<double>(samples, problem.partition, options.threads);
}

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#include "local_table.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>
#include <algorithm>
#include <atomic>
#include <climits>
#include <stdexcept>
#include <utility>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/kernels/stencil_corners.hpp"
#include "fuzzyq/stencil_table.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq::distributed::detail {

std::size_t LocalTable::bytes() const noexcept {
  return row_ptr.size() * sizeof(std::uint64_t) + col.size() * sizeof(std::int32_t) +
         weight.size() * sizeof(double) + weight_float.size() * sizeof(float) +
         reward.size() * sizeof(double) + terminal.size() + ghosts.size() * sizeof(std::size_t) +
         base.size() * sizeof(std::int32_t) + frac.size() * sizeof(double) + wrap.size() +
         (strides.size() + wrap_strides.size()) * sizeof(std::int64_t) +
         probability.size() * sizeof(double);
}

kernels::ExpectedStencilView LocalTable::expected_view() const noexcept {
  return {stencil_view(), probability};
}

kernels::StencilView LocalTable::stencil_view() const noexcept {
  kernels::StencilView v;
  v.dims = strides.size();
  v.strides = strides;
  v.base = base;
  v.frac = frac;
  v.reward = reward;
  v.terminal = terminal;
  v.wrap_strides = wrap_strides;
  v.wrap = wrap;
  return v;
}

kernels::CsrView LocalTable::view() const noexcept {
  return {row_ptr, col, weight, reward, terminal};
}

kernels::CsrViewFloat LocalTable::view_float() const noexcept {
  return {row_ptr, col, weight_float, reward, terminal};
}

namespace {

// The corners (global states) and weights of one row, in the layout's arithmetic.
class RowCorners {
 public:
  RowCorners(const ProductPartition& part, Layout layout)
      : part_(part),
        layout_(layout),
        index_(part.max_nonzeros()),
        degree_(part.max_nonzeros()),
        corner_(part.max_nonzeros()),
        frac_(part.dims()) {
    StencilStrides st = stencil_strides(part);
    strides_ = std::move(st.strides);
    wrap_strides_ = std::move(st.wrap_strides);
  }

  // Fills index()/degree() for the row whose next state is x; returns their count.
  std::size_t of(std::span<const double> x) {
    if (layout_ != Layout::stencil) return part_.membership(x, index_, degree_);
    const ProductPartition::Cell cell = part_.cell(x, frac_);
    const auto base = static_cast<std::int32_t>(cell.base);
    const auto wrap = static_cast<std::uint8_t>(cell.wrap);
    kernels::StencilView one;
    one.dims = part_.dims();
    one.strides = strides_;
    one.base = std::span<const std::int32_t>(&base, 1);
    one.frac = frac_;
    one.reward = std::span<const double>(&unused_reward_, 1);
    one.wrap_strides = wrap_strides_;
    if (!wrap_strides_.empty()) one.wrap = std::span<const std::uint8_t>(&wrap, 1);
    const std::size_t n = kernels::stencil_corners(one, 0, corner_.data(), degree_.data());
    for (std::size_t c = 0; c < n; ++c) index_[c] = static_cast<std::int32_t>(corner_[c]);
    return n;
  }
  [[nodiscard]] const std::vector<std::int32_t>& index() const noexcept { return index_; }
  [[nodiscard]] const std::vector<double>& degree() const noexcept { return degree_; }

 private:
  const ProductPartition& part_;
  Layout layout_;
  std::vector<std::int32_t> index_;
  std::vector<double> degree_;
  std::vector<std::int64_t> corner_;
  std::vector<double> frac_;
  std::vector<std::int64_t> strides_, wrap_strides_;
  double unused_reward_ = 0.0;
};

template <class Body>
void parallel_rows(std::size_t rows, const Body& body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 1024),
                    [&](const tbb::blocked_range<std::size_t>& range) { body(range); });
}

// The rows of a run of one interior: the longest run of rows for which reads_ghost is 0 (given per
// sub-row: a row reads a ghost when any of its t.samples sub-rows does).
void set_interior(LocalTable& t, std::vector<std::uint8_t> reads_ghost) {
  if (t.samples > 1) {
    // Node-major sub-rows (ModelSamples): sub-row q is row q % rows.
    const std::size_t rows = reads_ghost.size() / t.samples;
    std::vector<std::uint8_t> rows_read(rows, 0);
    for (std::size_t q = 0; q < reads_ghost.size(); ++q) rows_read[q % rows] |= reads_ghost[q];
    reads_ghost = std::move(rows_read);
  }
  const std::size_t rows = reads_ghost.size();
  std::size_t run_begin = 0;
  for (std::size_t r = 0; r <= rows; ++r) {
    if (r == rows || reads_ghost[r] != 0) {
      if (r - run_begin > t.interior_end - t.interior_begin) {
        t.interior_begin = run_begin;
        t.interior_end = r;
      }
      run_begin = r + 1;
    }
  }
}

// The stencil form of the rows (t.stencil set), unless expanding them into CSR would hold less
// (then false, and t's stencil fields are left empty); a stochastic model's always.
bool stencil_rows(LocalTable& t, const ModelSamples& s, const ProductPartition& part) {
  const std::size_t d = s.dims, rows = s.rows(), m = s.actions;
  const StateBlock own = t.own;
  auto [strides, wrap_strides] = stencil_strides(part);
  const bool periodic = !wrap_strides.empty();
  std::vector<std::int32_t> base(rows);  // global, until the window is known
  std::vector<double> frac(rows * d);
  std::vector<std::uint8_t> wrap(periodic ? rows : 0);
  parallel_rows(rows, [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t r = range.begin(); r != range.end(); ++r) {
      const auto cell = part.cell(std::span<const double>(s.next.data() + r * d, d),
                                  std::span<double>(frac.data() + r * d, d));
      base[r] = static_cast<std::int32_t>(cell.base);
      if (periodic) wrap[r] = static_cast<std::uint8_t>(cell.wrap);
    }
  });
  kernels::StencilView global;
  global.dims = d;
  global.strides = strides;
  global.base = base;
  global.frac = frac;
  global.reward = s.reward;
  global.terminal = s.terminal;
  global.wrap_strides = wrap_strides;
  global.wrap = wrap;
  // Every corner a row reads, zero weights included (the kernels read them all): the lowest and
  // highest, then which states of that range are read.
  const auto each_corner = [&](std::size_t r, auto&& f) {
    if (s.terminal[r] != 0) return;
    std::int64_t index[std::size_t{1} << kernels::kMaxStencilDims];
    double weight[std::size_t{1} << kernels::kMaxStencilDims];
    const std::size_t n = kernels::stencil_corners(global, r, index, weight);
    for (std::size_t c = 0; c < n; ++c) f(static_cast<std::size_t>(index[c]));
  };
  using Window = std::pair<std::size_t, std::size_t>;  // [lo, hi)
  const Window window = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, rows, 1024), Window{own.begin, own.end},
      [&](const tbb::blocked_range<std::size_t>& range, Window w) {
        for (std::size_t r = range.begin(); r != range.end(); ++r) {
          each_corner(r, [&](std::size_t state) {
            w.first = std::min(w.first, state);
            w.second = std::max(w.second, state + 1);
          });
        }
        return w;
      },
      [](Window a, Window b) {
        return Window{std::min(a.first, b.first), std::max(a.second, b.second)};
      });
  const std::size_t lo = window.first, hi = window.second;
  std::vector<std::uint8_t> read(hi - lo, 0), reads_ghost(rows, 0);
  parallel_rows(rows, [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t r = range.begin(); r != range.end(); ++r) {
      each_corner(r, [&](std::size_t state) {
        if (state >= own.begin && state < own.end) return;
        std::atomic_ref<std::uint8_t>(read[state - lo]).store(1, std::memory_order_relaxed);
        reads_ghost[r] = 1;
      });
    }
  });
  std::vector<std::size_t> ghosts;
  for (std::size_t k = 0; k < read.size(); ++k) {
    if (read[k] != 0) ghosts.push_back(lo + k);
  }
  // The memory of each form: the window's two theta buffers against the expanded corners.
  std::size_t non_terminal = 0;
  for (std::uint8_t x : s.terminal) non_terminal += x == 0 ? 1 : 0;
  const std::size_t theta_row = 2 * m * sizeof(double);
  const std::size_t as_stencil =
      rows * (sizeof(std::int32_t) + d * sizeof(double)) + wrap.size() + (hi - lo) * theta_row;
  const std::size_t as_csr =
      non_terminal * (std::size_t{1} << d) * (sizeof(std::int32_t) + sizeof(double)) +
      (rows + 1) * sizeof(std::uint64_t) + (own.size() + ghosts.size()) * theta_row;
  if (as_stencil > as_csr && s.samples == 1) return false;
  if (hi - lo > static_cast<std::size_t>(INT32_MAX)) {
    throw std::invalid_argument(
        fmt::format("a window of {} states exceeds the 32-bit stencil bases", hi - lo));
  }
  for (auto& b : base)
    b = static_cast<std::int32_t>(static_cast<std::int64_t>(b) -
                                  static_cast<std::int64_t>(own.begin));
  t.stencil = true;
  t.window_begin = lo;
  t.window_states = hi - lo;
  t.strides = std::move(strides);
  t.wrap_strides = std::move(wrap_strides);
  t.base = std::move(base);
  t.frac = std::move(frac);
  if (std::any_of(wrap.begin(), wrap.end(), [](std::uint8_t w) { return w != 0; }))
    t.wrap = std::move(wrap);
  t.ghosts = std::move(ghosts);
  set_interior(t, reads_ghost);
  return true;
}

// The CSR form: the partition's memberships, or a stencil's corners expanded.
void csr_rows(LocalTable& t, const ModelSamples& s, const ProductPartition& part) {
  const std::size_t d = s.dims, rows = s.rows();
  const Layout layout = t.layout;
  const StateBlock own = t.own;
  const auto next_of = [&](std::size_t r) {
    return std::span<const double>(s.next.data() + r * d, d);
  };

  // Pass 1 counts each row's entries, pass 2 writes them (global states first).
  t.row_ptr.assign(rows + 1, 0);
  parallel_rows(rows, [&](const tbb::blocked_range<std::size_t>& range) {
    RowCorners corners(part, layout);
    for (std::size_t r = range.begin(); r != range.end(); ++r)
      t.row_ptr[r + 1] = s.terminal[r] != 0 ? 0 : corners.of(next_of(r));
  });
  for (std::size_t r = 0; r < rows; ++r) t.row_ptr[r + 1] += t.row_ptr[r];
  t.col.resize(t.row_ptr[rows]);
  if (layout == Layout::csr_float) {
    t.weight_float.resize(t.row_ptr[rows]);
  } else {
    t.weight.resize(t.row_ptr[rows]);
  }
  parallel_rows(rows, [&](const tbb::blocked_range<std::size_t>& range) {
    RowCorners corners(part, layout);
    for (std::size_t r = range.begin(); r != range.end(); ++r) {
      if (s.terminal[r] != 0) continue;
      const std::size_t n = corners.of(next_of(r));
      for (std::size_t k = 0; k < n; ++k) {
        const std::uint64_t at = t.row_ptr[r] + k;
        t.col[at] = corners.index()[k];
        if (layout == Layout::csr_float) {
          t.weight_float[at] = static_cast<float>(corners.degree()[k]);
        } else {
          t.weight[at] = corners.degree()[k];
        }
      }
    }
  });

  // The ghosts: every state read that another rank owns, once, ascending.
  const auto begin = static_cast<std::int64_t>(own.begin), end = static_cast<std::int64_t>(own.end);
  const auto is_ghost = [&](std::int32_t state) { return state < begin || state >= end; };
  for (std::int32_t state : t.col) {
    if (is_ghost(state)) t.ghosts.push_back(static_cast<std::size_t>(state));
  }
  tbb::parallel_sort(t.ghosts.begin(), t.ghosts.end());
  t.ghosts.erase(std::unique(t.ghosts.begin(), t.ghosts.end()), t.ghosts.end());
  if (own.size() + t.ghosts.size() > static_cast<std::size_t>(INT32_MAX)) {
    throw std::invalid_argument(
        fmt::format("{} own and {} ghost states exceed the 32-bit local state numbers", own.size(),
                    t.ghosts.size()));
  }

  // Local numbers, and which rows read a ghost.
  std::vector<std::uint8_t> reads_ghost(rows, 0);
  parallel_rows(rows, [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t r = range.begin(); r != range.end(); ++r) {
      for (std::uint64_t k = t.row_ptr[r]; k < t.row_ptr[r + 1]; ++k) {
        const std::int32_t state = t.col[k];
        if (!is_ghost(state)) {
          t.col[k] = static_cast<std::int32_t>(state - begin);
          continue;
        }
        const auto g =
            std::lower_bound(t.ghosts.begin(), t.ghosts.end(), static_cast<std::size_t>(state)) -
            t.ghosts.begin();
        t.col[k] = static_cast<std::int32_t>(own.size() + static_cast<std::size_t>(g));
        reads_ghost[r] = 1;
      }
    }
  });
  set_interior(t, reads_ghost);
}

}  // namespace

LocalTable compile_local(const Problem& problem, Layout layout, StateBlock own, int threads) {
  if (layout == Layout::stencil && problem.partition.dims() > kernels::kMaxStencilDims) {
    throw std::invalid_argument(
        fmt::format("the stencil layout supports at most {} dimensions", kernels::kMaxStencilDims));
  }
  CompileOptions sampling;
  sampling.threads = threads;
  if (const std::size_t nodes = noise_nodes(problem.model->noise()).count();
      nodes > 1 && layout != Layout::stencil) {
    throw InputError(fmt::format(
        "model '{}' has {} disturbance nodes a row, which compile in the stencil layout only, not "
        "{}",
        problem.name, nodes, to_string(layout)));
  }
  const ModelSamples s = sample_model(problem, sampling, own.begin, own.end);
  LocalTable t;
  t.bounds = s.bounds;
  if (s.bounds.outside > 0) {
    const std::size_t r = s.bounds.first_row;
    const std::size_t rows = problem.partition.size() * s.actions;  // a single process's
    t.first_outside = first_out_of_bounds(problem, s);
    t.first_outside_at = s.node_of(r) * rows + s.state_of(r) * s.actions + s.action_of(r);
  }
  t.own = own;
  t.actions = s.actions;
  t.layout = layout;
  t.reward = s.reward;
  t.terminal = s.terminal;
  t.samples = s.samples;
  t.probability = s.probability;
  if (layout != Layout::stencil || !stencil_rows(t, s, problem.partition))
    csr_rows(t, s, problem.partition);
  return t;
}

void report_bounds(const Problem& problem, const LocalTable& table, bool strict, MPI_Comm comm) {
  const unsigned long long mine[2] = {table.bounds.outside, table.bounds.checked};
  unsigned long long all[2] = {0, 0};
  MPI_Allreduce(mine, all, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
  const unsigned long long at = table.first_outside_at;
  unsigned long long first = 0;
  MPI_Allreduce(&at, &first, 1, MPI_UNSIGNED_LONG_LONG, MPI_MIN, comm);
  if (all[0] == 0 || at != first) return;
  BoundsCount count = table.bounds;
  count.outside = all[0];
  count.checked = all[1];
  CompileOptions policy;
  policy.strict_bounds = strict;
  report_out_of_bounds(problem, count, table.first_outside, policy);
}

}  // namespace fuzzyq::distributed::detail

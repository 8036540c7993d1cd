// SPDX-License-Identifier: MIT
#include "local_table.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <algorithm>
#include <stdexcept>

#include "fuzzyq/kernels/stencil_corners.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq::distributed::detail {

std::size_t LocalTable::bytes() const noexcept {
  return row_ptr.size() * sizeof(std::uint64_t) + col.size() * sizeof(std::int32_t) +
         weight.size() * sizeof(double) + weight_float.size() * sizeof(float) +
         reward.size() * sizeof(double) + terminal.size() + ghosts.size() * sizeof(std::size_t);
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
        frac_(part.dims()),
        strides_(part.dims()) {
    bool periodic = false;
    for (std::size_t k = 0; k < part.dims(); ++k) {
      strides_[k] = static_cast<std::int64_t>(part.stride(k));
      periodic = periodic || part.dim(k).is_periodic();
    }
    // As build_stencil: the seam cell's upper corner is center 0 again.
    if (periodic) {
      for (std::size_t k = 0; k < part.dims(); ++k)
        wrap_strides_.push_back(-static_cast<std::int64_t>(part.dim(k).size() - 1) * strides_[k]);
    }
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

}  // namespace

LocalTable compile_local(const Problem& problem, Layout layout, StateBlock own, int threads) {
  if (layout == Layout::stencil && problem.partition.dims() > kernels::kMaxStencilDims) {
    throw std::invalid_argument(
        fmt::format("the stencil layout supports at most {} dimensions", kernels::kMaxStencilDims));
  }
  CompileOptions sampling;
  sampling.threads = threads;
  const ModelSamples s = sample_model(problem, sampling, own.begin, own.end);
  const ProductPartition& part = problem.partition;
  const std::size_t d = s.dims, rows = s.rows();
  LocalTable t;
  t.own = own;
  t.actions = s.actions;
  t.layout = layout;
  t.reward = s.reward;
  t.terminal = s.terminal;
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
  return t;
}

}  // namespace fuzzyq::distributed::detail

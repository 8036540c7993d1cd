// SPDX-License-Identifier: MIT
#pragma once

// The row bodies that both sweeps share (the oneTBB serial/parallel pattern): the Jacobi sweep runs
// them over blocks of rows on many threads, the Gauss-Seidel sweep over all rows in order. There
// are two: one for any action count, whose per-action sums are formed in chunks of 8, 4, 2 and 1
// actions kept in registers (a chunk's width is known at compile time, so one body serves every
// count without a specialisation per count), and one for exactly 9 actions (simd9.hpp's 8 + 1
// lanes, the paper's count). Sums run over the corners in stored order and use madd(), exactly as
// the reference twins do, so every body returns the reference's bits.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fuzzyq/kernels/csr_view.hpp"
#include "fuzzyq/kernels/row_rule.hpp"
#include "fuzzyq/kernels/stencil_corners.hpp"
#include "fuzzyq/kernels/stencil_view.hpp"
#include "madd.hpp"
#include "self_row.hpp"
#include "simd9.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail {

// Scratch for the per-action sums of one row; on the stack for the usual small action sets.
class ActionScratch {
 public:
  explicit ActionScratch(std::size_t actions)
      : heap_(actions > kStack ? actions : 0), data_(actions > kStack ? heap_.data() : stack_) {}
  double* data() noexcept { return data_; }

 private:
  static constexpr std::size_t kStack = 64;
  double stack_[kStack];
  std::vector<double> heap_;
  double* data_;
};

// Where a row body reads theta (row-major). One buffer for the Jacobi and Gauss-Seidel sweeps; for
// the block Gauss-Seidel sweep, the states of the row's own block from the buffer being updated
// and every other state from the previous iterate.
// A state is signed: a distributed solve's stencil rows number states from the rank's first
// own state, so the ghosts below it are negative and theta points into a window that holds them.
struct OneTheta {
  const double* theta;
  [[nodiscard]] const double* row(std::ptrdiff_t state, std::size_t m) const noexcept {
    return theta + state * static_cast<std::ptrdiff_t>(m);
  }
  [[nodiscard]] double value(std::size_t r) const noexcept { return theta[r]; }
};

struct BlockTheta {
  const double* previous;
  const double* current;
  std::size_t begin, end;  // the block's states
  [[nodiscard]] const double* row(std::ptrdiff_t state, std::size_t m) const noexcept {
    const auto s = static_cast<std::size_t>(state);  // never negative: one process's states
    return (s - begin < end - begin ? current : previous) + s * m;
  }
  [[nodiscard]] double value(std::size_t r) const noexcept { return current[r]; }
};

// |a - b| without a branch: b - a is exactly -(a - b), so this equals a > b ? a - b : b - a.
inline double abs_diff(double a, double b) noexcept { return std::fabs(a - b); }

inline double best_of(const double* acc, std::size_t m) noexcept {
  double best = acc[0];
  for (std::size_t j = 1; j < m; ++j) best = acc[j] > best ? acc[j] : best;
  return best;
}

// The row's value from its per-action sums acc[0 .. m) by `Rule`; `own` is the weight of the row's
// own state among its corners (used by the self rule only).
template <RowRule Rule, class Src>
inline double finish_row(const double* acc, std::size_t m, double gamma, double reward,
                         const Src& src, std::size_t r, double own) noexcept {
  if constexpr (Rule == RowRule::paper) {
    (void)src, (void)r, (void)own;
    return madd(gamma, best_of(acc, m), reward);
  } else {
    const std::size_t j = r % m;
    double other = -std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < m; ++a) other = a != j && acc[a] > other ? acc[a] : other;
    return self_row_value(reward, gamma, acc[j], own, src.value(r), other, m > 1);
  }
}

// The same from the 8 + 1 lanes of Acc9.
template <RowRule Rule, class Acc, class Src>
inline double finish_row9(const Acc& acc, double gamma, double reward, const Src& src,
                          std::size_t r, double own) noexcept {
  if constexpr (Rule == RowRule::paper) {
    (void)src, (void)r, (void)own;
    return madd(gamma, acc.best(), reward);
  } else {
    double q[9];
    for (std::size_t a = 0; a < 8; ++a) q[a] = acc.lane(a);
    q[8] = acc.last;
    return finish_row<Rule>(q, 9, gamma, reward, src, r, own);
  }
}

// The per-action sums of actions [a0, a0 + W) over a row's n corners, each one chain in corner
// order, into q[a0 .. a0 + W): corner c is (index(c), weight(c)).
template <std::size_t W, class Corner, class Src>
inline void chunk_sums(std::size_t n, const Corner& corner, const Src& src, std::size_t m,
                       std::size_t a0, double* q) noexcept {
  double acc[W];
  for (std::size_t j = 0; j < W; ++j) acc[j] = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    const auto [state, w] = corner(c);
    const double* row = src.row(state, m) + a0;
    for (std::size_t j = 0; j < W; ++j) acc[j] = madd(w, row[j], acc[j]);
  }
  for (std::size_t j = 0; j < W; ++j) q[a0 + j] = acc[j];
}

// All m per-action sums of a row into q: chunks of 8 actions, then one of 4, 2 and 1 for the rest
// (m = 5 is 4 + 1, m = 15 is 8 + 4 + 2 + 1), each pass over the corners keeping its sums in
// registers. The corners' theta lines stay in L1 between passes.
template <class Corner, class Src>
inline void action_sums(std::size_t n, const Corner& corner, const Src& src, std::size_t m,
                        double* q) noexcept {
  std::size_t a0 = 0;
  for (; m - a0 >= 8; a0 += 8) chunk_sums<8>(n, corner, src, m, a0, q);
  if ((m - a0) & 4U) {
    chunk_sums<4>(n, corner, src, m, a0, q);
    a0 += 4;
  }
  if ((m - a0) & 2U) {
    chunk_sums<2>(n, corner, src, m, a0, q);
    a0 += 2;
  }
  if ((m - a0) & 1U) chunk_sums<1>(n, corner, src, m, a0, q);
}

// reward[r] + gamma * max_j' sum_k w_k theta[col_k * m + j'] for CSR row r (or its self value);
// q: scratch for m sums.
// Where a row's m sums live: a local array when M (the count, 0: known at run time) is known, so
// that the compiler keeps them in registers through the maximum, else the caller's scratch.
template <std::size_t M>
struct Sums {
  double local[M == 0 ? 1 : M];
  double* data(double* scratch) noexcept {
    if constexpr (M == 0) {
      return scratch;
    } else {
      (void)scratch;
      return local;
    }
  }
};

template <std::size_t M, RowRule Rule, class W, class Src>
inline double csr_row(const CsrViewOf<W>& t, std::size_t actions, double gamma, const Src& src,
                      std::size_t r, double* scratch) noexcept {
  if (t.terminal[r]) return t.reward[r];
  const std::size_t m = M == 0 ? actions : M;
  Sums<M> sums;
  double* q = sums.data(scratch);
  const std::uint64_t begin = t.row_ptr[r];
  const auto corner = [&](std::size_t c) {
    return std::pair{static_cast<std::size_t>(t.col[begin + c]),
                     static_cast<double>(t.weight[begin + c])};
  };
  const auto n = static_cast<std::size_t>(t.row_ptr[r + 1] - begin);
  action_sums(n, corner, src, m, q);
  double own = 0.0;
  if constexpr (Rule == RowRule::self) {
    for (std::size_t c = 0; c < n; ++c) {
      const auto [state, w] = corner(c);
      own += state == r / m ? w : 0.0;
    }
  }
  return finish_row<Rule>(q, m, gamma, t.reward[r], src, r, own);
}

// The weight of state i among the n corners, added in corner order as the reference does.
inline double own_weight(std::size_t n, const std::int64_t* index, const double* weight,
                         std::size_t i) noexcept {
  double own = 0.0;
  for (std::size_t c = 0; c < n; ++c)
    own += index[c] == static_cast<std::int64_t>(i) ? weight[c] : 0.0;
  return own;
}

// A stencil body's dimension D: a constant up to a largest one, or kDimsAtRunTime (the table's
// own, read at run time) for every dimension above it (with_dims). A body with the dimension fixed
// unrolls its corner loops; one body for every larger dimension saves the build the copies. Where
// that measured slower per row, the dimension stays fixed further (docs/DESIGN.md, the kernel
// surface): up to 4-D for the chunked body of any action count, up to 6-D for the 9-action row
// body, split9 and the cell body.
inline constexpr std::size_t kFixedDims = 4;
inline constexpr std::size_t kFixedDims9 = 6;
template <std::size_t D, class Table>
inline std::size_t dims_of(const Table& t) noexcept {
  return D == kDimsAtRunTime ? t.dims : D;
}
template <std::size_t D, class Table>
inline std::size_t corner_count(const Table& t) noexcept {
  return std::size_t{1} << dims_of<D>(t);
}
// Room for the corners of any table a body of dimension D serves.
template <std::size_t D>
constexpr std::size_t max_corners() noexcept {
  return std::size_t{1} << (D == kDimsAtRunTime ? kMaxStencilDims : D);
}

// A body's dimension and corners per row: constants unless D is kDimsAtRunTime, so that a fixed
// dimension's corner loops keep constant trip counts (a base of the class bodies).
template <std::size_t D>
class BodyDims {
 public:
  template <class Table>
  explicit BodyDims(const Table& t) noexcept : dims_(dims_of<D>(t)) {}
  [[nodiscard]] std::size_t dims() const noexcept {
    if constexpr (D == kDimsAtRunTime) {
      return dims_;
    } else {
      return D;
    }
  }
  [[nodiscard]] std::size_t n_corners() const noexcept { return std::size_t{1} << dims(); }

 private:
  std::size_t dims_;
};

template <std::size_t D, std::size_t M, RowRule Rule, class Src>
inline double stencil_row(const StencilView& t, std::size_t actions, double gamma, const Src& src,
                          std::size_t r, double* scratch) noexcept {
  if (t.is_terminal(r)) return t.reward[r];
  const std::size_t m = M == 0 ? actions : M;
  Sums<M> sums;
  double* q = sums.data(scratch);
  const std::size_t n = corner_count<D>(t);
  std::int64_t index[max_corners<D>()];
  double weight[max_corners<D>()];
  stencil_corners<D>(t, r, index, weight);
  const auto corner = [&](std::size_t c) {
    return std::pair{static_cast<std::ptrdiff_t>(index[c]), weight[c]};
  };
  action_sums(n, corner, src, m, q);
  const double own = Rule == RowRule::self ? own_weight(n, index, weight, r / m) : 0.0;
  return finish_row<Rule>(q, m, gamma, t.reward[r], src, r, own);
}

// The same two row bodies for exactly 9 actions, through the 8 + 1 lane split of simd9.hpp. They
// add in the same order as the generic ones, so they return the same bits.
template <class Acc, RowRule Rule, class W, class Src>
inline double csr_row9(const CsrViewOf<W>& t, double gamma, const Src& src,
                       std::size_t r) noexcept {
  if (t.terminal[r]) return t.reward[r];
  Acc acc;
  const std::uint64_t end = t.row_ptr[r + 1];
  double own = 0.0;
  for (std::uint64_t k = t.row_ptr[r]; k < end; ++k) {
    const double w = static_cast<double>(t.weight[k]);
    const auto state = static_cast<std::size_t>(t.col[k]);
    acc.add(w, src.row(state, 9));
    if constexpr (Rule == RowRule::self) own += state == r / 9 ? w : 0.0;
  }
  return finish_row9<Rule>(acc, gamma, t.reward[r], src, r, own);
}

template <class Acc, std::size_t D, RowRule Rule, class Src>
inline double stencil_row9(const StencilView& t, double gamma, const Src& src,
                           std::size_t r) noexcept {
  if (t.is_terminal(r)) return t.reward[r];
  const std::size_t n = corner_count<D>(t);
  std::int64_t index[max_corners<D>()];
  double weight[max_corners<D>()];
  stencil_corners<D>(t, r, index, weight);
  Acc acc;
  for (std::size_t c = 0; c < n; ++c) {
    acc.add(weight[c], src.row(static_cast<std::ptrdiff_t>(index[c]), 9));
  }
  const double own = Rule == RowRule::self ? own_weight(n, index, weight, r / 9) : 0.0;
  return finish_row9<Rule>(acc, gamma, t.reward[r], src, r, own);
}

// Calls f.template operator()<Rule>() for the rule.
template <class F>
inline decltype(auto) with_rule(RowRule rule, F&& f) {
  if (rule == RowRule::self) return f.template operator()<RowRule::self>();
  return f.template operator()<RowRule::paper>();
}

// Calls f.template operator()<M>() with M = 2, 3 or 5 where kFewCorners (CSR rows and stencils of
// 1 or 2 dimensions), since there a body for the count measured 1.4 to 1.9x faster than the
// chunked one (docs/DESIGN.md, the kernel surface); else with 0, the chunked body for any count.
// A lean copy (target.hpp) has the chunked body only.
template <bool kFewCorners, class F>
inline decltype(auto) with_small_counts(std::size_t actions, F&& f) {
  if constexpr (FUZZYQ_KERNEL_LEAN || !kFewCorners) {
    (void)actions;
    return f.template operator()<0>();
  } else {
    switch (actions) {
      case 2:
        return f.template operator()<2>();
      case 3:
        return f.template operator()<3>();
      case 5:
        return f.template operator()<5>();
      default:
        return f.template operator()<0>();
    }
  }
}

// Calls f.template operator()<D>() for the stencil's dimension: D = dims up to kFixed,
// kDimsAtRunTime above it. std::invalid_argument for a dimension outside 1 to kMaxStencilDims,
// which no body has room for.
template <std::size_t kFixed, std::size_t D = 1, class F>
inline decltype(auto) with_dims(std::size_t dims, F&& f) {
  static_assert(kFixed <= kMaxStencilDims);
  if constexpr (D == 1) {
    if (dims < 1 || dims > kMaxStencilDims) {
      throw std::invalid_argument("a stencil of " + std::to_string(dims) +
                                  " dimensions: the kernels take 1 to " +
                                  std::to_string(kMaxStencilDims));
    }
  }
  if constexpr (D > kFixed) {
    (void)dims;
    return f.template operator()<kDimsAtRunTime>();
  } else {
    if (dims == D) return f.template operator()<D>();
    return with_dims<kFixed, D + 1>(dims, f);
  }
}

// The row body of a table, chosen once per sweep: f(row) is called with row(src, r, scratch) for a
// theta source src (OneTheta, BlockTheta), specialised for the paper's 9 actions (simd9.hpp; not in
// a lean copy) and for the rule. The sweep drivers take their bodies from here, so the choice is
// written once.
template <class W, class F>
inline decltype(auto) with_csr_row(const CsrViewOf<W>& t, std::size_t actions, double gamma,
                                   RowRule rule, F&& f) {
  return with_rule(rule, [&]<RowRule Rule>() {
    if constexpr (!FUZZYQ_KERNEL_LEAN) {
      if (actions == 9) {
        return f([&](const auto& src, std::size_t r, double*) {
          return csr_row9<Acc9, Rule>(t, gamma, src, r);
        });
      }
    }
    return with_small_counts<true>(actions, [&]<std::size_t M>() {
      return f([&](const auto& src, std::size_t r, double* scratch) {
        return csr_row<M, Rule>(t, actions, gamma, src, r, scratch);
      });
    });
  });
}

template <class F>
inline decltype(auto) with_stencil_row(const StencilView& t, std::size_t actions, double gamma,
                                       RowRule rule, F&& f) {
  return with_rule(rule, [&]<RowRule Rule>() {
    if constexpr (!FUZZYQ_KERNEL_LEAN) {
      if (actions == 9) {
        return with_dims<kFixedDims9>(t.dims, [&]<std::size_t D>() {
          return f([&](const auto& src, std::size_t r, double*) {
            return stencil_row9<Acc9, D, Rule>(t, gamma, src, r);
          });
        });
      }
    }
    return with_dims<kFixedDims>(t.dims, [&]<std::size_t D>() {
      constexpr bool kFewCorners = D != kDimsAtRunTime && D <= 2;
      return with_small_counts<kFewCorners>(actions, [&]<std::size_t M>() {
        return f([&](const auto& src, std::size_t r, double* scratch) {
          return stencil_row<D, M, Rule>(t, actions, gamma, src, r, scratch);
        });
      });
    });
  });
}

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail

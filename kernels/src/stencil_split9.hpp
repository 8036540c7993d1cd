// SPDX-License-Identifier: MIT
#pragma once

// The stencil body for 9 actions over the split9 theta layout (theta_layout.hpp), for 3 to 8
// dimensions: the sweep that issue 3's targets are about. It has two forms over one row
// computation: rows one at a time for Gauss-Seidel, which must see each row's update before the
// next, and all 9 rows of a state at once for Jacobi, where none of a state's rows reads what
// another writes.
//
// Per row, the corner sum is formed directly rather than contracted dimension by dimension:
//  - the 2^D corner weights are built as whole vectors (8 corners per vector, the last three
//    dimensions in the lanes: one multiply-add each), each vector then scaled by the weight of
//    its corner in the other dimensions;
//  - actions 0-7 are then one multiply-add per corner: the corner's aligned 64-byte line times
//    its weight broadcast;
//  - action 8 is the weight vectors times the corners' action-8 values, 4 pairs of adjacent
//    states (one 16-byte load each) per vector, left unsummed.
// The Gauss-Seidel form sums a row's corners in four interleaved chains (the rows come one at a
// time, so a single chain would wait on the FMA latency), which matches the reference to rounding
// only. The Jacobi form forms the 9 rows of a state side by side instead: each row's weights in
// the reference's product order (stencil_corners) and each per-action sum as one chain over the
// corners in order, exactly as the reference row does, with the 9 rows' chains interleaved so that
// they cover the latency together. So the Jacobi form equals the reference bitwise, as every body
// the solver may choose between must (docs/DESIGN.md, the sweep plan). Rows 0-7 of a state are
// then reduced together: their 8 maxima over actions 0-7 come out as one vector through a
// transposition (3 levels of shuffles and operations for 8 rows instead of 8 horizontal
// reductions each), and the state's new line is one vector multiply-add, one compare and one
// store, without a branch. Row 8 is finished alone. Either form is the same for any thread count.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "fuzzyq/kernels/stencil_view.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"
#include "madd.hpp"
#include "row_backup.hpp"
#include "self_row.hpp"
#include "simd9.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail {

// r[j] = op over the lanes of x[bitrev(j)]: a transposed reduction of 8 vectors. Pass the rows in
// bit-reversed order (0, 4, 2, 6, 1, 5, 3, 7) to get lane j = row j.
template <class Op>
inline v8d transpose_reduce(const v8d (&x)[8], Op op) noexcept {
  v8d y[4], z[2];
  for (int k = 0; k < 4; ++k) {  // halves: lanes 0-3 row 2k, 4-7 row 2k + 1
    y[k] = op(__builtin_shufflevector(x[2 * k], x[2 * k + 1], 0, 1, 2, 3, 8, 9, 10, 11),
              __builtin_shufflevector(x[2 * k], x[2 * k + 1], 4, 5, 6, 7, 12, 13, 14, 15));
  }
  for (int k = 0; k < 2; ++k) {  // quarters
    z[k] = op(__builtin_shufflevector(y[2 * k], y[2 * k + 1], 0, 1, 8, 9, 4, 5, 12, 13),
              __builtin_shufflevector(y[2 * k], y[2 * k + 1], 2, 3, 10, 11, 6, 7, 14, 15));
  }
  return op(__builtin_shufflevector(z[0], z[1], 0, 8, 2, 10, 4, 12, 6, 14),
            __builtin_shufflevector(z[0], z[1], 1, 9, 3, 11, 5, 13, 7, 15));
}

// Where the split9 body reads theta: one buffer (Jacobi, Gauss-Seidel), or for block Gauss-Seidel
// the block's own states from the buffer being updated and the others from the previous iterate.
struct Split9One {
  const double* theta;
  std::size_t states;
  [[nodiscard]] const double* line(std::int64_t s) const noexcept { return theta + 8 * s; }
  [[nodiscard]] v2d last_pair(std::int64_t s) const noexcept {
    return load2(theta + 8 * states + s);
  }
  [[nodiscard]] double at(std::size_t pos) const noexcept { return theta[pos]; }
};

struct Split9Block {
  const double* previous;
  const double* current;
  std::size_t states, begin, end;
  [[nodiscard]] bool in(std::int64_t s) const noexcept {
    return static_cast<std::size_t>(s) - begin < end - begin;
  }
  [[nodiscard]] const double* line(std::int64_t s) const noexcept {
    return (in(s) ? current : previous) + 8 * s;
  }
  // States s and s + 1 may lie either side of the block's edge.
  [[nodiscard]] v2d last_pair(std::int64_t s) const noexcept {
    const std::size_t at = 8 * states + static_cast<std::size_t>(s);
    return v2d{(in(s) ? current : previous)[at], (in(s + 1) ? current : previous)[at + 1]};
  }
  [[nodiscard]] double at(std::size_t pos) const noexcept { return current[pos]; }
};

template <std::size_t D, RowRule Rule = RowRule::paper>
class StencilSplit9 : BodyDims<D> {
 public:
  using BodyDims<D>::dims;
  using BodyDims<D>::n_corners;
  // D = kDimsAtRunTime serves every dimension above kFixedDims9 (row_backup.hpp, with_dims).
  static_assert(D == kDimsAtRunTime || (D >= 3 && D <= kMaxStencilDims));
  static constexpr std::size_t kMaxCorners = max_corners<D>();
  static constexpr std::size_t kMaxGroups = kMaxCorners / 8;  // weight vectors of 8 corners

  StencilSplit9(const StencilView& t, double gamma)
      : BodyDims<D>(t),
        base_(t.base.data()),
        frac_(t.frac.data()),
        reward_(t.reward.data()),
        terminal_(t.terminal.empty() ? nullptr : t.terminal.data()),
        states_(t.rows() / 9),
        gamma_(gamma) {
    // Corner pair p (corners 2p and 2p + 1) starts at the base's state plus the strides of the
    // dimensions whose bit is set in p; bit (D - 2 - k) of p stands for dimension k < D - 1.
    for (std::size_t p = 0; p < n_corners() / 2; ++p) {
      std::int64_t o = 0;
      for (std::size_t k = 0; k + 1 < dims(); ++k)
        o += ((p >> (dims() - 2 - k)) & 1U) ? t.strides[k] : 0;
      pair_[p] = o;
    }
  }

  [[nodiscard]] std::size_t states() const noexcept { return states_; }

  // Whether every corner of row r is one of the states [begin, end): the corners lie between the
  // base and the base plus the last pair's offset and 1 (split9 tables have no seam, so every
  // stride is positive).
  [[nodiscard]] bool corners_within(std::size_t r, std::size_t begin,
                                    std::size_t end) const noexcept {
    const auto lo = static_cast<std::size_t>(base_[r]);
    return lo >= begin && lo + static_cast<std::size_t>(pair_[n_corners() / 2 - 1]) + 1 < end;
  }

  // The weight vectors of 8 corners per row.
  [[nodiscard]] std::size_t n_groups() const noexcept { return n_corners() / 8; }

  // Row r's new value (the Gauss-Seidel form), reading theta from src (Split9One, Split9Block).
  template <class Src>
  double operator()(const Src& src, std::size_t r) const noexcept {
    if (terminal_ != nullptr && terminal_[r] != 0) return reward_[r];
    double own = 0.0;
    const std::size_t i = r / 9, j = r % 9;
    const double mine = Rule == RowRule::self ? src.at(j < 8 ? 8 * i + j : 8 * states_ + i) : 0.0;
    if constexpr (FUZZYQ_KERNEL_WIDE) {
      v8d b, p;
      sums(src, r, b, p, own);
      return finish(r, b, sum8(p), own, mine);
    } else {
      v4d b_lo, b_hi, p_lo, p_hi;
      sums4(src, r, b_lo, b_hi, p_lo, p_hi, own);
      const double s = sum8(p_lo, p_hi);
      if constexpr (Rule == RowRule::paper) {
        const double m = max8(b_lo, b_hi);  // finish()'s, without the 8-lane vector
        return madd(gamma_, s > m ? s : m, reward_[r]);
      } else {
        return finish(r, __builtin_shufflevector(b_lo, b_hi, 0, 1, 2, 3, 4, 5, 6, 7), s, own, mine);
      }
    }
  }

  // Computes the rows of states [begin, end) from theta into next (both split9) and returns the
  // largest |new - old| among them (the Jacobi form).
  double states(const double* theta, std::size_t begin, std::size_t end,
                double* next) const noexcept {
    return states(theta, theta + 8 * states_, begin, end, next, next + 8 * states_);
  }

  // The same with the lines (actions 0-7) and the action-8 values of each buffer given apart, both
  // at the table's state 0: a window of theta whose states below and above the table's are read
  // through the same pointers (the distributed solver's ghosts, jacobi_sweep_split9_window).
  double states(const double* lines, const double* last, std::size_t begin, std::size_t end,
                double* next_lines, double* next_last) const noexcept {
    v8d change8{};
    double change = 0.0;
    for (std::size_t i = begin; i != end; ++i)
      state(lines, last, i, next_lines, next_last, change8, change);
    const double c8 = max8(change8);
    return c8 > change ? c8 : change;
  }

 private:
  // Row r's value from its sums over actions 0-7 (b) and action 8 (s), the weight of its own state
  // among its corners and its old value (both for the self rule only), as the reference forms it.
  [[nodiscard]] double finish(std::size_t r, v8d b, double s, double own,
                              double mine) const noexcept {
    if constexpr (Rule == RowRule::paper) {
      (void)own, (void)mine;
      const double m = max8(b);
      return madd(gamma_, s > m ? s : m, reward_[r]);
    } else {
      const std::size_t j = r % 9;
      double q[9];
      for (std::size_t a = 0; a < 8; ++a) q[a] = b[a];
      q[8] = s;
      double other = -std::numeric_limits<double>::infinity();
      for (std::size_t a = 0; a < 9; ++a) other = a != j && q[a] > other ? q[a] : other;
      return self_row_value(reward_[r], gamma_, q[j], own, mine, other, true);
    }
  }

  void state(const double* theta, const double* theta8, std::size_t i, double* next, double* next8,
             v8d& change8, double& change) const noexcept {
    const std::size_t r0 = 9 * i;
    // The 9 rows' corner weights and their sums: one chain per row and action, in corner order.
    alignas(64) double w[9][kMaxCorners];
    std::int64_t base[9];
    for (std::size_t j = 0; j < 9; ++j) {
      weights(r0 + j, w[j]);
      base[j] = base_[r0 + j];
    }
    alignas(64) double own[9] = {};
    if constexpr (Rule == RowRule::self) {
      for (std::size_t j = 0; j < 9; ++j) own[j] = own_corner_weight(r0 + j, base[j], w[j]);
    }
    v8d sum[9] = {};
    double last[9] = {};
    if constexpr (FUZZYQ_KERNEL_WIDE) {
      corner_sums<0, 9>(theta, theta8, base, w, sum, last);
    } else {
      // 9 rows' sums are 18 4-lane registers and 9 scalars, more than 16 registers hold: three
      // passes of 3 rows each keep a pass's 9 chains in registers.
      v4d lo[9], hi[9];
      corner_sums4<0, 3>(theta, theta8, base, w, lo, hi, last);
      corner_sums4<3, 3>(theta, theta8, base, w, lo, hi, last);
      corner_sums4<6, 3>(theta, theta8, base, w, lo, hi, last);
      finish4(theta, theta8, i, next, next8, lo, hi, last, own, change8, change);
      return;
    }
    v8d best[8];
    // Bit-reversed slots, so that the transposed reductions put row j in lane j.
    constexpr int kSlot[8] = {0, 4, 2, 6, 1, 5, 3, 7};
    for (std::size_t j = 0; j < 8; ++j) best[kSlot[j]] = sum[j];
    const v8d a8 = load8(last);
    const auto max_op = [](v8d a, v8d b) { return a > b ? a : b; };
    const auto add_op = [](v8d a, v8d b) { return a + b; };
    const v8d old = load8(theta + 8 * i);
    const v8d reward = load8(reward_ + r0);
    v8d value;
    if constexpr (Rule == RowRule::paper) {
      const v8d m = transpose_reduce(best, max_op);
      value = gamma_ * (a8 > m ? a8 : m) + reward;
    } else {
      // Row j's own value q_j is lane j of its sums, the best of the others the rest of its lanes
      // and its action-8 sum: two more transposed reductions, over masked copies.
      v8d mine[8], others[8];
      const v8d ninf = splat8(-std::numeric_limits<double>::infinity());
      for (std::size_t j = 0; j < 8; ++j) {
        const v8l lane_j = kLane[j] == 0;  // all-ones in lane j
        const int slot = kSlot[j];
        mine[slot] = lane_j ? best[slot] : v8d{};
        others[slot] = lane_j ? ninf : best[slot];
      }
      const v8d q = transpose_reduce(mine, add_op);
      const v8d m = transpose_reduce(others, max_op);
      const v8d c = a8 > m ? a8 : m;
      const v8d w = load8(own);
      const v8d self = (gamma_ * (q - w * old) + reward) / (1.0 - gamma_ * w);
      const v8d rest = gamma_ * c + reward;
      value = self > rest ? self : rest;
    }
    if (terminal_ != nullptr) value = terminal8(r0) ? reward : value;
    const v8d d = value > old ? value - old : old - value;
    change8 = change8 < d ? d : change8;
    store8(next + 8 * i, value);

    const double v = terminal_ != nullptr && terminal_[r0 + 8] != 0
                         ? reward_[r0 + 8]
                         : finish(r0 + 8, sum[8], last[8], own[8], theta8[i]);
    const double dv = abs_diff(v, theta8[i]);
    change = change < dv ? dv : change;
    next8[i] = v;
  }

  // Rows J0 .. J0 + N - 1 of a state: per row and action one chain of multiply-adds over the
  // corners in order, the N rows' chains interleaved.
  template <std::size_t J0, std::size_t N>
  void corner_sums(const double* theta, const double* theta8, const std::int64_t* base,
                   const double (*w)[kMaxCorners], v8d* sum, double* last) const noexcept {
    for (std::size_t c = 0; c < n_corners(); ++c) {
      const std::int64_t o = pair_[c / 2] + static_cast<std::int64_t>(c % 2);
#pragma GCC unroll 9
      for (std::size_t j = J0; j < J0 + N; ++j) {
        const std::int64_t at = base[j] + o;
        sum[j] = splat8(w[j][c]) * load8(theta + 8 * at) + sum[j];
        last[j] = madd(w[j][c], theta8[at], last[j]);
      }
    }
  }

  // The same with 4-lane halves: g++ keeps an array of 8-lane vectors wider than the registers
  // in memory and moves it through general registers, so the narrow targets name the halves.
  template <std::size_t J0, std::size_t N>
  void corner_sums4(const double* theta, const double* theta8, const std::int64_t* base,
                    const double (*w)[kMaxCorners], v4d* lo_out, v4d* hi_out,
                    double* last) const noexcept {
    v4d lo[N] = {}, hi[N] = {};
    double l[N] = {};
    for (std::size_t c = 0; c < n_corners(); ++c) {
      const std::int64_t o = pair_[c / 2] + static_cast<std::int64_t>(c % 2);
#pragma GCC unroll 9
      for (std::size_t j = 0; j < N; ++j) {
        const std::int64_t at = base[J0 + j] + o;
        const double wj = w[J0 + j][c];
        const v4d w4{wj, wj, wj, wj};
        lo[j] = w4 * load4(theta + 8 * at) + lo[j];
        hi[j] = w4 * load4(theta + 8 * at + 4) + hi[j];
        l[j] = madd(wj, theta8[at], l[j]);
      }
    }
    for (std::size_t j = 0; j < N; ++j) {
      lo_out[J0 + j] = lo[j];
      hi_out[J0 + j] = hi[j];
      last[J0 + j] = l[j];
    }
  }

  // The end of state i in 4-lane halves (the narrow targets): what state() does with 8-lane
  // vectors, each transposed reduction as max8_rows4 (the same tree, so the same maxima). g++
  // lowers the 8-lane shuffles of transpose_reduce() without 8-lane registers to one scalar
  // operation at a time.
  void finish4(const double* theta, const double* theta8, std::size_t i, double* next,
               double* next8, const v4d* lo, const v4d* hi, const double* last, const double* own,
               v8d& change8, double& change) const noexcept {
    const std::size_t r0 = 9 * i;
    // Per row, the larger of its halves lane by lane: of all its lanes for the paper rule, of all
    // but its own (lane j, -inf) for the self rule, whose own sum q_j is then lane j + 0, as the
    // transposed sum of the lane and 7 zeros forms it.
    v4d m[8];
    alignas(32) double own_sum[8];
#pragma GCC unroll 8
    for (std::size_t j = 0; j < 8; ++j) {
      v4d l = lo[j], h = hi[j];
      if constexpr (Rule == RowRule::self) {
        constexpr double kNinf = -std::numeric_limits<double>::infinity();
        if (j < 4) {
          own_sum[j] = l[j] + 0.0;
          l[j] = kNinf;
        } else {
          own_sum[j] = h[j - 4] + 0.0;
          h[j - 4] = kNinf;
        }
      }
      m[j] = l > h ? l : h;
    }
    // Whether any of rows 0-7 is terminal: rarely, so the lane masks are formed only then.
    std::uint64_t terminal8 = 0;
    if (terminal_ != nullptr) __builtin_memcpy(&terminal8, terminal_ + r0, sizeof(terminal8));
    v4d d[2];
    for (std::size_t h = 0; h < 2; ++h) {
      const v4d best = max8_rows4(m[4 * h], m[4 * h + 1], m[4 * h + 2], m[4 * h + 3]);
      const std::size_t at = 8 * i + 4 * h;
      const v4d a8 = load4(last + 4 * h);
      const v4d old = load4(theta + at);
      const v4d reward = load4(reward_ + r0 + 4 * h);
      v4d value;
      if constexpr (Rule == RowRule::paper) {
        value = gamma_ * (a8 > best ? a8 : best) + reward;
      } else {
        const v4d q = load4(own_sum + 4 * h);
        const v4d c = a8 > best ? a8 : best;
        const v4d w = load4(own + 4 * h);
        const v4d self = (gamma_ * (q - w * old) + reward) / (1.0 - gamma_ * w);
        const v4d rest = gamma_ * c + reward;
        value = self > rest ? self : rest;
      }
      if (terminal8 != 0) value = terminal4(r0 + 4 * h) ? reward : value;
      d[h] = value > old ? value - old : old - value;
      store4(next + at, value);
    }
    const v8d d8 = __builtin_shufflevector(d[0], d[1], 0, 1, 2, 3, 4, 5, 6, 7);
    change8 = change8 < d8 ? d8 : change8;

    double v = reward_[r0 + 8];
    if (terminal_ == nullptr || terminal_[r0 + 8] == 0) {
      if constexpr (Rule == RowRule::paper) {
        const double best8 = max8(lo[8], hi[8]);  // finish()'s, without the 8-lane vector
        v = madd(gamma_, last[8] > best8 ? last[8] : best8, reward_[r0 + 8]);
      } else {
        v = finish(r0 + 8, __builtin_shufflevector(lo[8], hi[8], 0, 1, 2, 3, 4, 5, 6, 7), last[8],
                   own[8], theta8[i]);
      }
    }
    const double dv = abs_diff(v, theta8[i]);
    change = change < dv ? dv : change;
    next8[i] = v;
  }

  // The weight of row r's own state among its corners w (row r's base state `base`), added in
  // corner order as own_weight() adds them: corner 2p + bit where pair p starts at it, or one
  // below.
  [[nodiscard]] double own_corner_weight(std::size_t r, std::int64_t base,
                                         const double* w) const noexcept {
    const std::int64_t at = static_cast<std::int64_t>(r / 9) - base;
    double own = 0.0;
    for (std::size_t p = 0; p < n_corners() / 2; ++p) {
      own += pair_[p] == at ? w[2 * p] : 0.0;
      own += pair_[p] + 1 == at ? w[2 * p + 1] : 0.0;
    }
    return own;
  }

  // All-ones lanes where rows r0 .. r0 + 3 are terminal.
  [[nodiscard]] v4l terminal4(std::size_t r0) const noexcept {
    using u8x4 = unsigned char __attribute__((vector_size(4)));
    u8x4 t;
    __builtin_memcpy(&t, terminal_ + r0, sizeof(t));
    return __builtin_convertvector(t, v4l) != 0;
  }

  // All-ones lanes where rows r0 .. r0 + 7 are terminal.
  [[nodiscard]] v8l terminal8(std::size_t r0) const noexcept {
    using u8x8 = unsigned char __attribute__((vector_size(8)));
    u8x8 t;
    __builtin_memcpy(&t, terminal_ + r0, sizeof(t));
    return __builtin_convertvector(t, v8l) != 0;
  }

  // Lane j minus j: zero exactly in lane j (for the per-lane masks of the self rule).
  static constexpr v8l kLane[8] = {{0, 1, 2, 3, 4, 5, 6, 7},       {-1, 0, 1, 2, 3, 4, 5, 6},
                                   {-2, -1, 0, 1, 2, 3, 4, 5},     {-3, -2, -1, 0, 1, 2, 3, 4},
                                   {-4, -3, -2, -1, 0, 1, 2, 3},   {-5, -4, -3, -2, -1, 0, 1, 2},
                                   {-6, -5, -4, -3, -2, -1, 0, 1}, {-7, -6, -5, -4, -3, -2, -1, 0}};

  // Row r's corner weights in the reference's product order, ((1 * a_0) * a_1) * ... * a_(D-1)
  // (stencil_corners), corner 8q + l in w[8q + l]: the weight over dimensions 0 to D - 4 first
  // (lane-invariant within a group), then one vector product per remaining dimension.
  void weights(std::size_t r, double* w) const noexcept {
    const double* f = frac_ + r * dims();
    if constexpr (!FUZZYQ_KERNEL_WIDE) {
      // The same products in 4-lane halves (corner_sums4 says why): lanes 0-3 of a group have
      // the lower weight along dimension D - 3, lanes 4-7 the upper.
      const v4d c0_1{1, 0, 1, 0}, c1_1{-1, 1, -1, 1};
      const v4d c0_2{1, 1, 0, 0}, c1_2{-1, -1, 1, 1};
      const v4d one{1, 1, 1, 1}, zero{0, 0, 0, 0};
      const v4d f3 = splat4(f[dims() - 3]);
      const v4d a3_lo = -one * f3 + one;
      const v4d a3_hi = one * f3 + zero;
      const v4d a2 = c1_2 * splat4(f[dims() - 2]) + c0_2;
      const v4d a1 = c1_1 * splat4(f[dims() - 1]) + c0_1;
      for (std::size_t q = 0; q < n_groups(); ++q) {
        double g = 1.0;
        for (std::size_t k = 0; k + 3 < dims(); ++k)
          g *= ((q >> (dims() - 4 - k)) & 1U) ? f[k] : 1.0 - f[k];
        const v4d g4 = splat4(g);
        store4(w + 8 * q, ((g4 * a3_lo) * a2) * a1);
        store4(w + 8 * q + 4, ((g4 * a3_hi) * a2) * a1);
      }
      return;
    }
    const v8d c0_1{1, 0, 1, 0, 1, 0, 1, 0}, c1_1{-1, 1, -1, 1, -1, 1, -1, 1};
    const v8d c0_2{1, 1, 0, 0, 1, 1, 0, 0}, c1_2{-1, -1, 1, 1, -1, -1, 1, 1};
    const v8d c0_3{1, 1, 1, 1, 0, 0, 0, 0}, c1_3{-1, -1, -1, -1, 1, 1, 1, 1};
    const v8d a3 = c1_3 * splat8(f[dims() - 3]) + c0_3;
    const v8d a2 = c1_2 * splat8(f[dims() - 2]) + c0_2;
    const v8d a1 = c1_1 * splat8(f[dims() - 1]) + c0_1;
    for (std::size_t q = 0; q < n_groups(); ++q) {
      double g = 1.0;
      for (std::size_t k = 0; k + 3 < dims(); ++k)
        g *= ((q >> (dims() - 4 - k)) & 1U) ? f[k] : 1.0 - f[k];
      store8(w + 8 * q, ((splat8(g) * a3) * a2) * a1);
    }
  }

  // Row r's sums: best = per action 0-7 the weighted corner sum, part = per lane the weighted
  // action-8 values (its lanes still to be added); for the self rule, own = the weight of the row's
  // own state among its corners.
  template <class Src>
  void sums(const Src& src, std::size_t r, v8d& best, v8d& part, double& own) const noexcept {
    const double* f = frac_ + r * dims();
    // Lane l of a weight vector is corner 8q + l: bit 0 of l is dimension D - 1, bit 1 D - 2,
    // bit 2 D - 3; bit (D - 4 - k) of the group q is dimension k < D - 3. The weight along a
    // dimension is c0 + c1 f, that is 1 - f or f, rounded once as 1.0 - f would be.
    const v8d c0_1{1, 0, 1, 0, 1, 0, 1, 0}, c1_1{-1, 1, -1, 1, -1, 1, -1, 1};
    const v8d c0_2{1, 1, 0, 0, 1, 1, 0, 0}, c1_2{-1, -1, 1, 1, -1, -1, 1, 1};
    const v8d c0_3{1, 1, 1, 1, 0, 0, 0, 0}, c1_3{-1, -1, -1, -1, 1, 1, 1, 1};
    const v8d lanes =
        ((c1_3 * splat8(f[dims() - 3]) + c0_3) * (c1_2 * splat8(f[dims() - 2]) + c0_2)) *
        (c1_1 * splat8(f[dims() - 1]) + c0_1);
    alignas(64) double w[kMaxCorners];
    v8d wv[kMaxGroups];
    for (std::size_t q = 0; q < n_groups(); ++q) {
      double g = 1.0;
      for (std::size_t k = 0; k + 3 < dims(); ++k)
        g *= ((q >> (dims() - 4 - k)) & 1U) ? f[k] : 1.0 - f[k];
      wv[q] = dims() == 3 ? lanes : lanes * g;
      store8(w + 8 * q, wv[q]);
    }

    const std::int64_t base = base_[r];
    // Actions 0-7: four independent chains of multiply-adds, one corner each in turn.
    v8d acc[4] = {};
    for (std::size_t p = 0; p < n_corners() / 2; ++p) {
      const std::int64_t s = base + pair_[p];
      acc[(2 * p) % 4] = splat8(w[2 * p]) * load8(src.line(s)) + acc[(2 * p) % 4];
      acc[(2 * p + 1) % 4] = splat8(w[2 * p + 1]) * load8(src.line(s + 1)) + acc[(2 * p + 1) % 4];
    }
    best = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    own = Rule == RowRule::self ? own_corner_weight(r, base, w) : 0.0;
    // Action 8: corners 2p and 2p + 1 are adjacent doubles, 4 pairs per vector.
    part = v8d{};
    for (std::size_t q = 0; q < n_groups(); ++q) {
      const std::int64_t* o = pair_ + 4 * q;
      part = wv[q] * join_pairs(src.last_pair(base + o[0]), src.last_pair(base + o[1]),
                                src.last_pair(base + o[2]), src.last_pair(base + o[3])) +
             part;
    }
  }

  // The same in 4-lane halves for the narrow targets (corner_sums4 says why), with the same
  // operations per lane: best and part as lanes 0-3 (lo) and 4-7 (hi).
  template <class Src>
  void sums4(const Src& src, std::size_t r, v4d& best_lo, v4d& best_hi, v4d& part_lo, v4d& part_hi,
             double& own) const noexcept {
    const double* f = frac_ + r * dims();
    const v4d c0_1{1, 0, 1, 0}, c1_1{-1, 1, -1, 1};
    const v4d c0_2{1, 1, 0, 0}, c1_2{-1, -1, 1, 1};
    const v4d one{1, 1, 1, 1}, zero{0, 0, 0, 0};
    const v4d f3 = splat4(f[dims() - 3]);
    const v4d a2 = c1_2 * splat4(f[dims() - 2]) + c0_2;
    const v4d a1 = c1_1 * splat4(f[dims() - 1]) + c0_1;
    const v4d lanes_lo = ((-one * f3 + one) * a2) * a1;
    const v4d lanes_hi = ((one * f3 + zero) * a2) * a1;
    alignas(64) double w[kMaxCorners];
    v4d w_lo[kMaxGroups], w_hi[kMaxGroups];
    for (std::size_t q = 0; q < n_groups(); ++q) {
      double g = 1.0;
      for (std::size_t k = 0; k + 3 < dims(); ++k)
        g *= ((q >> (dims() - 4 - k)) & 1U) ? f[k] : 1.0 - f[k];
      w_lo[q] = dims() == 3 ? lanes_lo : lanes_lo * g;
      w_hi[q] = dims() == 3 ? lanes_hi : lanes_hi * g;
      store4(w + 8 * q, w_lo[q]);
      store4(w + 8 * q + 4, w_hi[q]);
    }
    const std::int64_t base = base_[r];
    // Actions 0-7: four independent chains of multiply-adds, one corner each in turn.
    v4d lo[4] = {}, hi[4] = {};
    for (std::size_t c = 0; c < n_corners(); ++c) {
      const double* x = src.line(base + pair_[c / 2] + static_cast<std::int64_t>(c % 2));
      const v4d w4 = splat4(w[c]);
      lo[c % 4] = w4 * load4(x) + lo[c % 4];
      hi[c % 4] = w4 * load4(x + 4) + hi[c % 4];
    }
    best_lo = (lo[0] + lo[1]) + (lo[2] + lo[3]);
    best_hi = (hi[0] + hi[1]) + (hi[2] + hi[3]);
    own = Rule == RowRule::self ? own_corner_weight(r, base, w) : 0.0;
    // Action 8: corners 2p and 2p + 1 are adjacent doubles, 2 pairs per half.
    part_lo = v4d{};
    part_hi = v4d{};
    for (std::size_t q = 0; q < n_groups(); ++q) {
      const std::int64_t* o = pair_ + 4 * q;
      part_lo = w_lo[q] * __builtin_shufflevector(src.last_pair(base + o[0]),
                                                  src.last_pair(base + o[1]), 0, 1, 2, 3) +
                part_lo;
      part_hi = w_hi[q] * __builtin_shufflevector(src.last_pair(base + o[2]),
                                                  src.last_pair(base + o[3]), 0, 1, 2, 3) +
                part_hi;
    }
  }

  const std::int32_t* base_;
  const double* frac_;
  const double* reward_;
  const std::uint8_t* terminal_;
  std::size_t states_;
  double gamma_;
  std::int64_t pair_[kMaxCorners / 2];
};

// Calls f(body) with the StencilSplit9<D, Rule> body of t; `who` names the sweep in the error
// thrown when the table does not allow split9, or this copy has no split9 body (a lean one,
// target.hpp: split9_sweeps_built() is false while it is active, so the engine never asks).
template <class F>
inline double with_split9(const StencilView& t, std::size_t actions, double gamma, RowRule rule,
                          const char* who, F&& f) {
  if (!split9_fits(t, actions)) {
    throw std::invalid_argument(
        std::string(who) +
        ": split9 needs 9 actions, 3 to 8 dimensions, a last stride of 1 and no row across a "
        "periodic seam");
  }
  if constexpr (FUZZYQ_KERNEL_LEAN) {
    (void)gamma, (void)rule, (void)f;
    throw std::invalid_argument(std::string(who) + ": " + kNoSplit9);
  } else {
    return with_rule(rule, [&]<RowRule Rule>() {
      return with_dims<kFixedDims9>(t.dims, [&]<std::size_t D>() {
        if constexpr (D != kDimsAtRunTime && D < 3) {
          return 0.0;  // excluded above
        } else {
          return f(StencilSplit9<D, Rule>(t, gamma));
        }
      });
    });
  }
}

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail

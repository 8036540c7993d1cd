// SPDX-License-Identifier: MIT
// The Jacobi sweep over a cell-major table (cell_table.hpp): one group of up to 8 rows of one cell
// at a time, one row per lane. Per group:
//  - the 2^D corner weights as 8-lane vectors over the group's rows, formed as stencil_corners()
//    forms a row's (products in dimension order, starting from 1);
//  - per action, a chain of multiply-adds over the corners in order, each corner's theta entry
//    broadcast from memory into all lanes (one instruction with AVX-512's embedded broadcast): the
//    reference's sum, lane by lane;
//  - actions in balanced chunks of up to 16, so that a chunk's sums stay in registers for any
//    action count;
//  - the rule's value, the change against the old theta, and one scattered store per row.
// Compiled with -ffp-contract=fast so that `w * x + acc` on vectors fuses exactly where madd()
// does on scalars (simd9.hpp): every lane rounds as the reference row does.
#if defined(__x86_64__)
#include <immintrin.h>  // the masked scatter; before target.hpp's pragma, as every outside header
#endif
#include "target.hpp"  // what the other kernels include, then this copy's CPU target

#include "entry_points.hpp"
#include "parallel_blocks.hpp"
#include "row_backup.hpp"
#include "simd9.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET {

namespace {

using detail::load8;
using detail::splat8;
using detail::v8d;
using detail::v8l;

inline v8l splat8l(std::int64_t x) noexcept { return v8l{x, x, x, x, x, x, x, x}; }

inline v8l load8l(const std::int64_t* p) noexcept {
  v8l v;
  __builtin_memcpy(&v, p, sizeof(v));
  return v;
}

using v8i = int __attribute__((vector_size(32)));

inline v8i load8i(const std::int32_t* p) noexcept {
  v8i v;
  __builtin_memcpy(&v, p, sizeof(v));
  return v;
}

// What the chunks of a group's actions leave for the rule: the running maximum (paper), or the
// row's own sum and the best of the other actions (self).
struct Fold {
  v8d best;
  v8d mine;
  v8d other;
};

template <std::size_t D, RowRule Rule>
class CellBody : detail::BodyDims<D> {
 public:
  using detail::BodyDims<D>::dims;
  using detail::BodyDims<D>::n_corners;
  // D = kDimsAtRunTime serves every dimension above kFixedDims9 (row_backup.hpp, with_dims).
  static constexpr std::size_t kMaxCorners = detail::max_corners<D>();

  // Up to 16 sums per chunk with AVX-512: 16 chains of multiply-adds in flight cover the FMA
  // latency, and with the weights they still fit in 32 vector registers. Without it an 8-lane sum
  // is two registers or more: 4 sums per chunk, so that the copies without AVX-512, where the
  // planner never estimates this order (sweep_planner.hpp), build in a quarter of the time.
  static constexpr std::size_t kMaxChunk = FUZZYQ_KERNEL_WIDE ? 16 : 4;
  // Groups of fewer rows are computed a row at a time: a group's vector work is the same for 1 row
  // as for 8 (docs/PERFORMANCE.md).
  static constexpr std::size_t kMinLanes = 4;

  CellBody(const CellTable& t, double gamma)
      : detail::BodyDims<D>(t),
        t_(t),
        gamma_(gamma),
        m_(t.actions),
        chunks_((t.actions + kMaxChunk - 1) / kMaxChunk) {
    // Corner c's first entry in theta, relative to the base state's, for groups off the seams.
    offset_[0] = 0;
    for (std::size_t k = 0, n = 1; k < dims(); ++k, n *= 2) {
      for (std::size_t c = n; c-- > 0;) {
        offset_[2 * c + 1] = offset_[c] + t.strides[k] * static_cast<std::int64_t>(m_);
        offset_[2 * c] = offset_[c];
      }
    }
  }

  // The groups [begin, end) from theta into next; returns their largest change.
  double groups(const double* theta, std::size_t begin, std::size_t end,
                double* next) const noexcept {
    v8d change{};
    double lone_change = 0.0;
    detail::ActionScratch q(m_);
    for (std::size_t g = begin; g != end; ++g) {
      // A lean copy (target.hpp) computes every group a row at a time: the same bits.
      if constexpr (!FUZZYQ_KERNEL_LEAN) {
        if (t_.count(g) >= kMinLanes) {
          change = group(theta, g, next, change);
          continue;
        }
      }
      lone_change = std::max(lone_change, lone_rows(theta, g, next, q.data()));
    }
    return std::max(detail::max8(change), lone_change);
  }

 private:
  v8d group(const double* theta, std::size_t g, double* next, v8d change) const noexcept {
    const auto p = static_cast<std::size_t>(t_.first[g]);
    const std::size_t n = t_.count(g);
    alignas(64) v8d w[kMaxCorners];
    alignas(64) std::int64_t at[kMaxCorners];  // the corners' first entries in theta
    w[0] = splat8(1.0);
    weights<0>(p, w);
    corners(g, at);
    // Lanes n to 7 hold the next group's rows: computed alongside, never stored.
    const v8l row = load8l(&t_.row[p]);
    v8l action{};
    v8d own{};
    if constexpr (Rule == RowRule::self) {
      // Corner c is the row's own state where its first entry plus the action is the row.
      action = __builtin_convertvector(load8i(&t_.action[p]), v8l);
      for (std::size_t c = 0; c < n_corners(); ++c)
        own += splat8l(at[c]) + action == row ? w[c] : v8d{};
    }

    Fold fold{};
    fold.other = splat8(-std::numeric_limits<double>::infinity());
    for (std::size_t a0 = 0, c = 0; c < chunks_; ++c) {
      const std::size_t k = (m_ - a0) / (chunks_ - c);  // balanced: no short chain at the end
      with_width(k, [&]<std::size_t K>() { chunk<K>(theta, at, w, a0, action, fold); });
      a0 += k;
    }

    v8d old;
    for (std::size_t l = 0; l < 8; ++l) old[l] = theta[row[l]];
    const v8d reward = load8(&t_.reward[p]);
    const v8d gamma = splat8(gamma_);
    v8d value;
    if constexpr (Rule == RowRule::paper) {
      value = gamma * fold.best + reward;
    } else {
      // self_row_value(), lane by lane.
      const v8d b = (-own) * old + fold.mine;
      value = (gamma * b + reward) / ((-gamma) * own + splat8(1.0));
      if (m_ > 1) {
        const v8d rest = gamma * fold.other + reward;
        value = value > rest ? value : rest;
      }
    }
    if (!t_.terminal.empty()) {
      using u8x8 = unsigned char __attribute__((vector_size(8)));
      u8x8 flags;
      __builtin_memcpy(&flags, &t_.terminal[p], sizeof(flags));
      value = __builtin_convertvector(flags, v8l) != 0 ? reward : value;
    }
    const v8l lane{0, 1, 2, 3, 4, 5, 6, 7};
    const v8d d = value > old ? value - old : old - value;
    const v8l used = lane < splat8l(static_cast<std::int64_t>(n));
    change = (used & (d > change)) ? d : change;
    store_lanes(next, row, value, used, n);
    return change;
  }

  // next[row[l]] = value[l] for the lanes in use.
  static void store_lanes(double* next, v8l row, v8d value, v8l used, std::size_t n) noexcept {
#if FUZZYQ_KERNEL_WIDE
    (void)n;
    const __mmask8 mask =
        _mm512_cmpneq_epi64_mask(reinterpret_cast<__m512i>(used), _mm512_setzero_si512());
    _mm512_mask_i64scatter_pd(next, mask, reinterpret_cast<__m512i>(row),
                              reinterpret_cast<__m512d>(value), 8);
#else
    (void)used;
    for (std::size_t l = 0; l < n; ++l) next[row[l]] = value[l];
#endif
  }

  // A group of fewer than kMinLanes rows, one row at a time: its sums over the actions in 8-lane
  // vectors (the weights broadcast, the corners' entries loaded as lines), in the same order as the
  // lanes' and the reference's. Returns the largest change.
  double lone_rows(const double* theta, std::size_t g, double* next, double* q) const noexcept {
    alignas(64) std::int64_t at[kMaxCorners];
    corners(g, at);
    double change = 0.0;
    for (auto p = static_cast<std::size_t>(t_.first[g]);
         p != static_cast<std::size_t>(t_.first[g + 1]); ++p) {
      double w[kMaxCorners];
      w[0] = 1.0;
      for (std::size_t k = 0, n = 1; k < dims(); ++k, n *= 2) {
        const double hi = t_.fractions(k)[p];
        const double lo = 1.0 - hi;
        for (std::size_t c = n; c-- > 0;) {
          w[2 * c + 1] = w[c] * hi;
          w[2 * c] = w[c] * lo;
        }
      }
      const auto r = static_cast<std::size_t>(t_.row[p]);
      double value = t_.reward[p];
      if (t_.terminal.empty() || t_.terminal[p] == 0) {
        std::size_t a0 = 0;
        for (; a0 + 8 <= m_; a0 += 8) {
          v8d acc{};
          for (std::size_t c = 0; c < n_corners(); ++c)
            acc = splat8(w[c]) * load8(theta + at[c] + a0) + acc;
          detail::store8(q + a0, acc);
        }
        for (; a0 < m_; ++a0) {
          double acc = 0.0;
          for (std::size_t c = 0; c < n_corners(); ++c)
            acc = detail::madd(w[c], theta[at[c] + static_cast<std::int64_t>(a0)], acc);
          q[a0] = acc;
        }
        double own = 0.0;
        if constexpr (Rule == RowRule::self) {
          const auto first = static_cast<std::int64_t>(r - r % m_);
          for (std::size_t c = 0; c < n_corners(); ++c) own += at[c] == first ? w[c] : 0.0;
        }
        value = detail::finish_row<Rule>(q, m_, gamma_, value, detail::OneTheta{theta}, r, own);
      }
      change = std::max(change, detail::abs_diff(value, theta[r]));
      next[r] = value;
    }
    return change;
  }

  // The group's corners' first entries in theta.
  void corners(std::size_t g, std::int64_t* at) const noexcept {
    const std::int64_t first = t_.base[g] * static_cast<std::int64_t>(m_);
    const unsigned wrap = t_.wrap.empty() ? 0U : t_.wrap[g];
    if (wrap == 0) {
      for (std::size_t c = 0; c < n_corners(); ++c) at[c] = first + offset_[c];
      return;
    }
    at[0] = first;
    for (std::size_t k = 0, n = 1; k < dims(); ++k, n *= 2) {
      const std::int64_t step = static_cast<std::int64_t>(m_) *
                                (((wrap >> k) & 1U) != 0 ? t_.wrap_strides[k] : t_.strides[k]);
      for (std::size_t c = n; c-- > 0;) {
        at[2 * c + 1] = at[c] + step;
        at[2 * c] = at[c];
      }
    }
  }

  // The corner weights from dimension K on, as stencil_corners() forms them: corner c's weight
  // times (1 - f_K) and f_K become corners 2c and 2c + 1 (backwards, so that only finished slots
  // are overwritten). A loop of constant length per dimension, which the compiler unrolls; with
  // the dimension known at run time, each step asks whether the table has dimension K.
  template <std::size_t K>
  void weights(std::size_t p, v8d* w) const noexcept {
    if constexpr (K < (D == kDimsAtRunTime ? kMaxStencilDims : D)) {
      if (K >= dims()) return;
      const v8d hi = load8(t_.fractions(K) + p);
      const v8d lo = splat8(1.0) - hi;
      for (std::size_t c = std::size_t{1} << K; c-- > 0;) {
        w[2 * c + 1] = w[c] * hi;
        w[2 * c] = w[c] * lo;
      }
      weights<K + 1>(p, w);
    }
  }

  // Actions [a0, a0 + K): their sums over the corners, folded into the rule's running values in
  // action order (as best_of() and finish_row() take them).
  template <std::size_t K>
  void chunk(const double* theta, const std::int64_t* at, const v8d* w, std::size_t a0, v8l action,
             Fold& fold) const noexcept {
    v8d acc[K];
#if FUZZYQ_KERNEL_WIDE
    for (std::size_t j = 0; j < K; ++j) acc[j] = v8d{};
    for (std::size_t c = 0; c < n_corners(); ++c) {
      const double* x = theta + at[c] + static_cast<std::int64_t>(a0);
      const v8d wc = w[c];
      for (std::size_t j = 0; j < K; ++j) acc[j] = wc * splat8(x[j]) + acc[j];
    }
#else
    // 4-lane registers: the same multiply-adds per lane on two halves held apart, each broadcast
    // formed once for both (g++ lowers a whole 8-lane vector through the stack here: 2x slower).
    using v4d = detail::v4d;
    v4d lo[K], hi[K];
    for (std::size_t j = 0; j < K; ++j) lo[j] = hi[j] = v4d{};
    for (std::size_t c = 0; c < n_corners(); ++c) {
      const double* x = theta + at[c] + static_cast<std::int64_t>(a0);
      v4d wl, wh;
      __builtin_memcpy(&wl, &w[c], sizeof(wl));
      __builtin_memcpy(&wh, reinterpret_cast<const char*>(&w[c]) + sizeof(wl), sizeof(wh));
      for (std::size_t j = 0; j < K; ++j) {
        const v4d b = v4d{x[j], x[j], x[j], x[j]};
        lo[j] = wl * b + lo[j];
        hi[j] = wh * b + hi[j];
      }
    }
    for (std::size_t j = 0; j < K; ++j)
      acc[j] = __builtin_shufflevector(lo[j], hi[j], 0, 1, 2, 3, 4, 5, 6, 7);
#endif
    for (std::size_t j = 0; j < K; ++j) {
      const std::size_t a = a0 + j;
      if constexpr (Rule == RowRule::paper) {
        (void)action;
        fold.best = a == 0 ? acc[j] : (acc[j] > fold.best ? acc[j] : fold.best);
      } else {
        const v8l mine = action == splat8l(static_cast<std::int64_t>(a));
        fold.mine = mine ? acc[j] : fold.mine;
        fold.other = ((~mine) & (acc[j] > fold.other)) ? acc[j] : fold.other;
      }
    }
  }

  // Calls f.template operator()<k>() for 1 <= k <= kMaxChunk (widths above it are never built).
  template <std::size_t K = 1, class F>
  static void with_width(std::size_t k, F&& f) {
    if constexpr (K < kMaxChunk) {
      if (k == K) return f.template operator()<K>();
      return with_width<K + 1>(k, f);
    } else {
      return f.template operator()<kMaxChunk>();
    }
  }

  const CellTable& t_;
  double gamma_;
  std::size_t m_;
  std::size_t chunks_;
  std::int64_t offset_[kMaxCorners];
};

}  // namespace

double jacobi_sweep(const CellTable& t, double gamma, std::span<const double> theta,
                    std::span<double> next, RowRule rule) {
  if (theta.size() != t.rows || next.size() != t.rows) {
    throw std::invalid_argument("jacobi_sweep: theta has " + std::to_string(theta.size()) +
                                " and theta_next " + std::to_string(next.size()) +
                                " entries for a cell table of " + std::to_string(t.rows) + " rows");
  }
  if (t.groups() == 0) return 0.0;
  return detail::with_rule(rule, [&]<RowRule Rule>() {
    return detail::with_dims<detail::kFixedDims9>(t.dims, [&]<std::size_t D>() {
      const CellBody<D, Rule> body(t, gamma);
      // 512 groups, up to 4096 rows: as the row-order drivers' grain. A cancelled sweep stops
      // between runs of groups of about as many row terms (detail::CancelCheck).
      const std::size_t run =
          std::max<std::size_t>(1, 512 * 9 / std::max<std::size_t>(1, t.actions));
      return detail::parallel_block_max(
          0, t.groups(), std::min<std::size_t>(512, run), [&](std::size_t begin, std::size_t end) {
            double change = 0.0;
            for (std::size_t g = begin; g < end; g += run) {
              if (g != begin && detail::task_group_cancelling()) return change;
              change = std::max(change,
                                body.groups(theta.data(), g, std::min(g + run, end), next.data()));
            }
            return change;
          });
    });
  });
}

bool cell_sweep_is_wide() noexcept {
#if FUZZYQ_KERNEL_WIDE
  return true;
#else
  return false;
#endif
}

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET

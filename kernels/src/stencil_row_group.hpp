// SPDX-License-Identifier: MIT
#pragma once

// The stencil body for few actions (2 to kMaxGroupActions): the Jacobi sweep's rows in groups of
// 4 or 8. A row's per-action sum is one chain of multiply-adds over its 2^d corners in order, as
// the reference forms it, so a row of M actions has only M chains: with 2 or 3 actions one row at
// a time waits on the FMA latency at every corner (about 4 cycles a link, 16 to 64 links a chain),
// and the chunked body (row_backup.hpp) runs at a fraction of the FMA rate. A group's rows side by
// side are 4 M or 8 M independent chains, which cover the latency, each still added in corner
// order: the same bits as the reference. The group's corner weights are built together, one
// vector per corner with a lane per row, in the reference's product order.
//
// A group with a terminal row or a row across a periodic seam goes through the one-row body
// instead (jacobi_row_groups, sweep_drivers.hpp): both are rare, and they would cost the plain
// groups a branch per corner.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/kernels/row_rule.hpp"
#include "fuzzyq/kernels/stencil_view.hpp"
#include "madd.hpp"
#include "row_backup.hpp"
#include "simd9.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail {

// The action counts that have a grouped body (2 to 5, the counts measured). From 8 actions on the
// chunked body's chunks of 8 hold 8 chains per pass already; 6 and 7 keep it too.
inline constexpr std::size_t kMaxGroupActions = kGroupedRowsMaxActions;

// Rows per group: 4 in 1 or 2 dimensions, 8 above, where a row's 2^d corners make its chains
// long (measured in docs/PERFORMANCE.md, the shapes' table).
template <std::size_t D>
inline constexpr std::size_t kGroupRows = (D != kDimsAtRunTime && D <= 2) ? 4 : 8;

template <std::size_t N>
struct LanesOf;
template <>
struct LanesOf<4> {
  using type = v4d;
};
template <>
struct LanesOf<8> {
  using type = v8d;
};

template <std::size_t D, std::size_t M, RowRule Rule>
class StencilRowGroup : BodyDims<D> {
 public:
  using BodyDims<D>::dims;
  using BodyDims<D>::n_corners;
  static constexpr std::size_t kRows = kGroupRows<D>;  // the lanes of one weight vector
  using Lanes = typename LanesOf<kRows>::type;
  static constexpr std::size_t kMaxCorners = max_corners<D>();
  static_assert(M >= 2 && M <= kMaxGroupActions);

  StencilRowGroup(const StencilView& t, double gamma) : BodyDims<D>(t), t_(t), gamma_(gamma) {
    // Corner c's offset from the base: the strides of the dimensions whose bit is set in c, bit
    // (d - 1 - k) standing for dimension k (stencil_corners' lexicographic order).
    for (std::size_t c = 0; c < n_corners(); ++c) {
      std::int64_t o = 0;
      for (std::size_t k = 0; k < dims(); ++k)
        o += ((c >> (dims() - 1 - k)) & 1U) ? t.strides[k] : 0;
      offset_[c] = o * static_cast<std::int64_t>(M);
    }
  }

  // Whether rows [r0, r0 + kRows) may go through group(): none is terminal or across a seam.
  [[nodiscard]] bool plain(std::size_t r0) const noexcept {
    return (t_.terminal.empty() || none(t_.terminal.data() + r0)) &&
           (t_.wrap.empty() || none(t_.wrap.data() + r0));
  }

  // The new values of rows r0 .. r0 + kRows - 1 into out, reading theta (row-major) from src.
  template <class Src>
  void group(const Src& src, std::size_t r0, double* out) const noexcept {
    const std::size_t d = dims();
    // The corner weights, a lane per row: ((1 * a_0) * a_1) * ..., a_k the lower or upper weight
    // along dimension k, as stencil_corners() forms them.
    Lanes w[kMaxCorners];
    w[0] = Lanes{} + 1.0;
    const double* f = t_.frac.data() + r0 * d;
    std::size_t n = 1;
    for (std::size_t k = 0; k < d; ++k) {
      Lanes hi;
      for (std::size_t g = 0; g < kRows; ++g) hi[g] = f[g * d + k];
      const Lanes lo = 1.0 - hi;
      for (std::size_t c = n; c-- > 0;) {
        w[2 * c + 1] = w[c] * hi;
        w[2 * c] = w[c] * lo;
      }
      n *= 2;
    }
    double acc[kRows][M] = {};
    const double* row[kRows];
    for (std::size_t g = 0; g < kRows; ++g)
      row[g] = src.row(static_cast<std::ptrdiff_t>(t_.base[r0 + g]), M);
    // A row's first 4 or 2 actions as one vector (lane j: action j's chain), the rest scalar.
    constexpr std::size_t kWide = M >= 4 ? 4 : 2;
    using Wide = std::conditional_t<kWide == 4, v4d, v2d>;
    Wide wide[kRows] = {};
    double rest[kRows][M - kWide + 1] = {};
    for (std::size_t c = 0; c < n_corners(); ++c) {
#pragma GCC unroll 8
      for (std::size_t g = 0; g < kRows; ++g) {
        const double wc = w[c][g];
        const double* p = row[g] + offset_[c];
        Wide x;
        std::memcpy(&x, p, sizeof(x));
        wide[g] = wc * x + wide[g];  // fused under -ffp-contract=fast, per lane as madd()
        for (std::size_t j = kWide; j < M; ++j)
          rest[g][j - kWide] = madd(wc, p[j], rest[g][j - kWide]);
      }
    }
    for (std::size_t g = 0; g < kRows; ++g) {
      for (std::size_t j = 0; j < kWide; ++j) acc[g][j] = wide[g][j];
      for (std::size_t j = kWide; j < M; ++j) acc[g][j] = rest[g][j - kWide];
    }
    finish(src, r0, w, acc, out);
  }

 private:
  // Each row's value from its sums, by the rule.
  template <class Src>
  void finish(const Src& src, std::size_t r0, const Lanes* w, const double (&acc)[kRows][M],
              double* out) const noexcept {
    for (std::size_t g = 0; g < kRows; ++g) {
      const std::size_t r = r0 + g;
      double own = 0.0;
      if constexpr (Rule == RowRule::self) {
        // The weight of the row's own state among its corners, added in corner order.
        const std::int64_t at =
            (static_cast<std::int64_t>(r / M) - t_.base[r]) * static_cast<std::int64_t>(M);
        for (std::size_t c = 0; c < n_corners(); ++c) own += offset_[c] == at ? w[c][g] : 0.0;
      }
      out[g] = finish_row<Rule>(acc[g], M, gamma_, t_.reward[r], src, r, own);
    }
  }

  // Whether the kRows bytes at p are all zero.
  static bool none(const std::uint8_t* p) noexcept {
    std::conditional_t<kRows == 4, std::uint32_t, std::uint64_t> v;
    static_assert(sizeof(v) == kRows);
    std::memcpy(&v, p, sizeof(v));
    return v == 0;
  }

  const StencilView& t_;
  double gamma_;
  std::int64_t offset_[kMaxCorners];  // corner c's theta offset from the base's row, M per state
};

// Calls f(body, row) for the table's dimension and `actions` (2 to kMaxGroupActions): body a
// StencilRowGroup, row the one-row body of the same dimension and count (row_backup.hpp) for the
// rows that body does not take.
template <class F>
inline decltype(auto) with_row_group(const StencilView& t, std::size_t actions, double gamma,
                                     RowRule rule, F&& f) {
  return with_rule(rule, [&]<RowRule Rule>() {
    return with_dims<kFixedDims>(t.dims, [&]<std::size_t D>() {
      const auto run = [&]<std::size_t M>() {
        const StencilRowGroup<D, M, Rule> body(t, gamma);
        return f(body, [&](const auto& src, std::size_t r, double* scratch) {
          return stencil_row<D, M, Rule>(t, actions, gamma, src, r, scratch);
        });
      };
      static_assert(kMaxGroupActions == 5, "one case per count below");
      switch (actions) {
        case 2:
          return run.template operator()<2>();
        case 3:
          return run.template operator()<3>();
        case 4:
          return run.template operator()<4>();
        case 5:
          return run.template operator()<5>();
        default:
          throw std::invalid_argument("with_row_group: " + std::to_string(actions) +
                                      " actions (2 to " + std::to_string(kMaxGroupActions) + ")");
      }
    });
  });
}

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail

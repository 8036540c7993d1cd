// SPDX-License-Identifier: MIT
#pragma once

// The stencil row body for 9 actions over the split9 theta layout (theta_layout.hpp), for 3 to 8
// dimensions: the sweep that issue 3's targets are about. Per row:
//  - actions 0-7: each corner's values are one aligned 64-byte line, and the two corners that
//    differ in the last dimension are adjacent lines; the weighted sum is contracted dimension by
//    dimension (8 + 4 + 2 + 1 pairs of vector multiply-adds for D = 4);
//  - action 8: the values of corners 2c and 2c + 1 (states s and s + 1) are one 16-byte load, so
//    8 corners fill one vector; it is contracted the same way down to one vector, whose lanes are
//    weighted and added.
// The contraction adds in another order than the reference's corner loop, so this body matches
// the reference to rounding (tested to 1e-12 relative), not bitwise; it is still the same for any
// thread count, since every row is computed alike.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzzyq/kernels/stencil_view.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"
#include "madd.hpp"
#include "row_backup.hpp"
#include "simd9.hpp"

namespace fuzzyq::kernels::detail {

template <std::size_t D>
class StencilSplit9 {
 public:
  static_assert(D >= 3 && D <= kMaxStencilDims);
  static constexpr std::size_t kCorners = std::size_t{1} << D;
  static constexpr std::size_t kVectors = kCorners / 8;

  StencilSplit9(const StencilView& t, double gamma) : t_(t), states_(t.rows() / 9), gamma_(gamma) {
    // Corner pair p (corners 2p and 2p + 1) starts at the base's state plus the strides of the
    // dimensions whose bit is set in p; bit (D - 2 - k) of p stands for dimension k < D - 1.
    for (std::size_t p = 0; p < kCorners / 2; ++p) {
      std::int64_t o = 0;
      for (std::size_t k = 0; k + 1 < D; ++k) o += ((p >> (D - 2 - k)) & 1U) ? t.strides[k] : 0;
      pair_[p] = o;
    }
  }

  // Row r's new value, reading theta in the split9 layout. The sum over corners is contracted one
  // dimension at a time (the weights are a tensor product): first the last dimension within each
  // adjacent pair of lines, then pairs of pairs, and so on. That needs two scalar weights per
  // dimension instead of a broadcast weight per corner, and half the multiplies.
  double operator()(const double* theta, std::size_t r) const noexcept {
    if (t_.is_terminal(r)) return t_.reward[r];
    const double* f = t_.frac.data() + r * D;
    double hi[D], lo[D];
    for (std::size_t k = 0; k < D; ++k) {
      hi[k] = f[k];
      lo[k] = 1.0 - f[k];
    }
    const std::int64_t base = t_.base[r];
    const double* lines = theta + 8 * base;           // actions 0-7 of the base state
    const double* last = theta + 8 * states_ + base;  // action 8 of the base state

    // Actions 0-7. Pair p holds corners 2p and 2p + 1; bit (D - 2 - k) of p is dimension k.
    constexpr std::size_t kPairs = kCorners / 2;
    v8d s[kPairs];
    for (std::size_t p = 0; p < kPairs; ++p) {
      const double* line = lines + 8 * pair_[p];
      s[p] = lo[D - 1] * load8(line) + hi[D - 1] * load8(line + 8);
    }
    for (std::size_t k = D - 1, n = kPairs; k-- > 0; n /= 2) {
      for (std::size_t q = 0; q < n / 2; ++q) s[q] = lo[k] * s[2 * q] + hi[k] * s[2 * q + 1];
    }

    // Action 8: 4 pairs per vector; the vectors differ in dimensions 0 .. D-4, the lanes in the
    // last three. Contract across vectors, then weight the lanes and add them.
    v8d v[kVectors];
    for (std::size_t q = 0; q < kVectors; ++q) {
      const std::int64_t* o = pair_ + 4 * q;
      v[q] = load_pairs(last + o[0], last + o[1], last + o[2], last + o[3]);
    }
    for (std::size_t k = D - 3, n = kVectors; k-- > 0; n /= 2) {
      for (std::size_t q = 0; q < n / 2; ++q) v[q] = lo[k] * v[2 * q] + hi[k] * v[2 * q + 1];
    }
    const double h1 = hi[D - 3], l1 = lo[D - 3], h2 = hi[D - 2], l2 = lo[D - 2];
    const double h3 = hi[D - 1], l3 = lo[D - 1];
    const v8d a1{l1, l1, l1, l1, h1, h1, h1, h1};
    const v8d a2{l2, l2, h2, h2, l2, l2, h2, h2};
    const v8d a3{l3, h3, l3, h3, l3, h3, l3, h3};
    const double a8 = sum8(((v[0] * a1) * a2) * a3);
    const double m = max8(s[0]);
    return madd(gamma_, a8 > m ? a8 : m, t_.reward[r]);
  }

  [[nodiscard]] std::size_t states() const noexcept { return states_; }

 private:
  const StencilView& t_;
  std::size_t states_;
  double gamma_;
  std::int64_t pair_[kCorners / 2];
};

// Throws, naming the sweep `who`, unless table `t` with `actions` allows the split9 layout.
inline void require_split9(const StencilView& t, std::size_t actions, const char* who) {
  if (preferred_theta_layout(t, actions) != ThetaLayout::split9) {
    throw std::invalid_argument(
        std::string(who) + ": split9 needs 9 actions, 3 to 8 dimensions and a last stride of 1");
  }
}

// Calls f(body) with Body<D>(t, gamma) for t's dimension D; `who` names the sweep in the error
// thrown when the table does not allow split9. Body is StencilSplit9 (rows, for Gauss-Seidel) or
// StencilSplit9State (states, for Jacobi).
template <template <std::size_t> class Body, class F>
inline double with_split9(const StencilView& t, std::size_t actions, double gamma, const char* who,
                          F&& f) {
  require_split9(t, actions, who);
  return with_dims(t.dims, [&]<std::size_t D>() {
    if constexpr (D < 3) {
      return 0.0;  // excluded above
    } else {
      return f(Body<D>(t, gamma));
    }
  });
}

}  // namespace fuzzyq::kernels::detail

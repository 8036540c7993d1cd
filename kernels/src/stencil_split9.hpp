// SPDX-License-Identifier: MIT
#pragma once

// The stencil row body for 9 actions over the split9 theta layout (theta_layout.hpp), for 3 to 8
// dimensions: the sweep that issue 3's targets are about. Per row:
//  - the 2^D corner weights as 2^(D-3) vectors of 8: the last three dimensions vary across the
//    lanes, the others are a scalar prefix product; the products are formed in dimension order,
//    as in the reference;
//  - actions 0-7: one 8-lane FMA per corner on that corner's aligned 64-byte line;
//  - action 8: the values of corners 2c and 2c + 1 (states s and s + 1) are one 16-byte load, so 8
//    corners fill one vector and the sum over corners is 2^(D-3) FMAs and one horizontal add.
// The horizontal add sums action 8 in a different order than the reference's corner loop, so this
// body matches the reference to rounding (tested to 1e-12 relative), not bitwise; it is still the
// same for any thread count.

#include <cstddef>
#include <cstdint>

#include "fuzzyq/kernels/stencil_view.hpp"
#include "madd.hpp"
#include "simd9.hpp"

namespace fuzzyq::kernels::detail {

// Four pairs of adjacent doubles as one vector: 4 16-byte loads and 3 shuffles.
inline v8d load_pairs(const double* a, const double* b, const double* c, const double* d) noexcept {
  const v4d ab = __builtin_shufflevector(load2(a), load2(b), 0, 1, 2, 3);
  const v4d cd = __builtin_shufflevector(load2(c), load2(d), 0, 1, 2, 3);
  return __builtin_shufflevector(ab, cd, 0, 1, 2, 3, 4, 5, 6, 7);
}


template <std::size_t D>
class StencilSplit9 {
 public:
  static_assert(D >= 3 && D <= kMaxStencilDims);
  static constexpr std::size_t kCorners = std::size_t{1} << D;
  static constexpr std::size_t kVectors = kCorners / 8;

  StencilSplit9(const StencilView& t, std::size_t states) : t_(t), states_(states) {
    // Corner pair p (corners 2p and 2p + 1) starts at the base's state plus the strides of the
    // dimensions whose bit is set in p; bit (D - 2 - k) of p stands for dimension k < D - 1.
    for (std::size_t p = 0; p < kCorners / 2; ++p) {
      std::int64_t o = 0;
      for (std::size_t k = 0; k + 1 < D; ++k) o += ((p >> (D - 2 - k)) & 1U) ? t.strides[k] : 0;
      pair_[p] = o;
    }
  }

  // Row r's new value, reading theta in the split9 layout.
  double operator()(const double* theta, std::size_t r) const noexcept {
    if (t_.is_terminal(r)) return t_.reward[r];
    const double* f = t_.frac.data() + r * D;
    // Prefix products over dimensions 0 .. D-4, one per vector of 8 corners.
    double prefix[kVectors];
    prefix[0] = 1.0;
    std::size_t n = 1;
    for (std::size_t k = 0; k + 3 < D; ++k) {
      for (std::size_t q = n; q-- > 0;) {
        prefix[2 * q + 1] = prefix[q] * f[k];
        prefix[2 * q] = prefix[q] * (1.0 - f[k]);
      }
      n *= 2;
    }
    const double h1 = f[D - 3], l1 = 1.0 - h1;
    const double h2 = f[D - 2], l2 = 1.0 - h2;
    const double h3 = f[D - 1], l3 = 1.0 - h3;
    const v8d a1{l1, l1, l1, l1, h1, h1, h1, h1};
    const v8d a2{l2, l2, h2, h2, l2, l2, h2, h2};
    const v8d a3{l3, h3, l3, h3, l3, h3, l3, h3};

    const std::int64_t base = t_.base[r];
    const double* lines = theta + 8 * base;           // actions 0-7 of the base state
    const double* last = theta + 8 * states_ + base;  // action 8 of the base state
    // Four independent FMA chains (corners by c mod 4), so that the FMA latency overlaps.
    v8d acc[4] = {};
    v8d acc_last = {0, 0, 0, 0, 0, 0, 0, 0};
    for (std::size_t q = 0; q < kVectors; ++q) {
      const v8d w = ((prefix[q] * a1) * a2) * a3;
      const std::int64_t* o = pair_ + 4 * q;
      for (std::size_t p = 0; p < 4; ++p) {
        const double* pair = lines + 8 * o[p];  // corners 2p and 2p + 1: two adjacent lines
        acc[(2 * p) % 4] = w[2 * p] * load8(pair) + acc[(2 * p) % 4];
        acc[(2 * p + 1) % 4] = w[2 * p + 1] * load8(pair + 8) + acc[(2 * p + 1) % 4];
      }
      acc_last = w * load_pairs(last + o[0], last + o[1], last + o[2], last + o[3]) + acc_last;
    }
    const double a8 = sum8(acc_last);
    const double m = max8((acc[0] + acc[2]) + (acc[1] + acc[3]));
    return madd(gamma_, a8 > m ? a8 : m, t_.reward[r]);
  }

  void set_gamma(double gamma) noexcept { gamma_ = gamma; }

 private:
  const StencilView& t_;
  std::size_t states_;
  double gamma_ = 0.0;
  std::int64_t pair_[kCorners / 2];
};

}  // namespace fuzzyq::kernels::detail

// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>

#include "fuzzyq/kernels/stencil_view.hpp"

namespace fuzzyq::kernels {

// The 2^D corner states and weights of stencil row r, lexicographic with dimension 0 most
// significant; weight products are formed in dimension order, ((1 * a_0) * a_1) * ... A row
// across a periodic seam takes its step along a dimension from its wrap mask; a table without such
// rows has no masks (the test is on a loop invariant, so the branch predicts perfectly).
template <std::size_t D>
inline void stencil_corners(const StencilView& t, std::size_t r, std::int64_t* index,
                            double* weight) noexcept {
  const double* f = t.frac.data() + r * D;
  const unsigned wrap = t.wrap.empty() ? 0U : t.wrap[r];
  index[0] = t.base[r];
  weight[0] = 1.0;
  std::size_t n = 1;
  for (std::size_t k = 0; k < D; ++k) {
    const double hi = f[k];
    const double lo = 1.0 - hi;
    const std::int64_t step = ((wrap >> k) & 1U) != 0 ? t.wrap_strides[k] : t.strides[k];
    for (std::size_t c = n;
         c-- > 0;) {  // backwards, so that 2c and 2c + 1 overwrite only done slots
      index[2 * c + 1] = index[c] + step;
      index[2 * c] = index[c];
      weight[2 * c + 1] = weight[c] * hi;
      weight[2 * c] = weight[c] * lo;
    }
    n *= 2;
  }
}

// The same for the table's own dimension, known at run time: 2^dims corners are written.
inline std::size_t stencil_corners(const StencilView& t, std::size_t r, std::int64_t* index,
                                   double* weight) noexcept {
  switch (t.dims) {
#define FUZZYQ_DIMS_CASE(D)                  \
  case D:                                    \
    stencil_corners<D>(t, r, index, weight); \
    return std::size_t{1} << D;
    FUZZYQ_DIMS_CASE(1)
    FUZZYQ_DIMS_CASE(2)
    FUZZYQ_DIMS_CASE(3)
    FUZZYQ_DIMS_CASE(4)
    FUZZYQ_DIMS_CASE(5)
    FUZZYQ_DIMS_CASE(6)
    FUZZYQ_DIMS_CASE(7)
    FUZZYQ_DIMS_CASE(8)
#undef FUZZYQ_DIMS_CASE
    default:
      return 0;
  }
}

}  // namespace fuzzyq::kernels

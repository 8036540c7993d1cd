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
// D = 0 (kDimsAtRunTime) is the table's own dimension, read at run time: the same operations in
// the same order, for the bodies that serve the larger dimensions with one copy (with_dims,
// kernels/src/row_backup.hpp).
//
// Always inlined: the kernels' per-CPU copies call it from their own namespaces, and an
// out-of-line copy compiled with one copy's instructions would be this namespace's one definition
// for every caller (tests/kernels/check_targets.sh).
inline constexpr std::size_t kDimsAtRunTime = 0;
template <std::size_t D>
[[gnu::always_inline]] inline void stencil_corners(const StencilView& t, std::size_t r,
                                                   std::int64_t* index, double* weight) noexcept {
  const std::size_t dims = D == kDimsAtRunTime ? t.dims : D;
  const double* f = t.frac.data() + r * dims;
  const unsigned wrap = t.wrap.empty() ? 0U : t.wrap[r];
  index[0] = t.base[r];
  weight[0] = 1.0;
  std::size_t n = 1;
  for (std::size_t k = 0; k < dims; ++k) {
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

// The same for the table's own dimension, known at run time: 2^dims corners are written (0 for a
// dimension outside 1 to kMaxStencilDims).
[[gnu::always_inline]] inline std::size_t stencil_corners(const StencilView& t, std::size_t r,
                                                          std::int64_t* index,
                                                          double* weight) noexcept {
  if (t.dims < 1 || t.dims > kMaxStencilDims) return 0;
  stencil_corners<kDimsAtRunTime>(t, r, index, weight);
  return std::size_t{1} << t.dims;
}

}  // namespace fuzzyq::kernels

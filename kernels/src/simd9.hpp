// SPDX-License-Identifier: MIT
#pragma once

// The paper's 9 actions as one 8-lane vector plus one scalar. With GCC's vector extensions the
// 8 lanes are one AVX-512 register on this machine (two AVX2 or four SSE2 registers elsewhere), so
// a corner's contribution to the 9 per-action sums costs one vector FMA and one scalar FMA instead
// of nine scalar ones (measured in docs/PERFORMANCE.md). The file that includes this is compiled
// with -ffp-contract=fast so that `w * x + acc` on vectors fuses exactly where madd() does on
// scalars: on FMA hardware both fuse, elsewhere neither, and the reference twins still match
// bitwise.

#include <cstddef>

#include "madd.hpp"

namespace fuzzyq::kernels::detail {

using v8d = double __attribute__((vector_size(64)));

inline v8d load8(const double* p) noexcept {
  v8d v;
  __builtin_memcpy(&v, p, sizeof(v));
  return v;
}

inline double max8(v8d v) noexcept {
  double m = v[0];
  for (int l = 1; l < 8; ++l) m = v[l] > m ? v[l] : m;
  return m;
}

// Sums for actions 0-7 (vector) and 8 (scalar) over corners with theta rows of 9 doubles.
struct Acc9 {
  v8d lanes = {0, 0, 0, 0, 0, 0, 0, 0};
  double last = 0.0;

  void add(double w, const double* row) noexcept {
    lanes = w * load8(row) + lanes;  // fused under -ffp-contract=fast, per lane as madd()
    last = madd(w, row[8], last);
  }
  [[nodiscard]] double best() const noexcept {
    const double m = max8(lanes);
    return last > m ? last : m;
  }
};

}  // namespace fuzzyq::kernels::detail

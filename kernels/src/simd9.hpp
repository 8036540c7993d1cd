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

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail {

using v8d = double __attribute__((vector_size(64)));
using v4d = double __attribute__((vector_size(32)));
using v2d = double __attribute__((vector_size(16)));
using v8l = long long __attribute__((vector_size(64)));  // lane masks and indices
using v4l = long long __attribute__((vector_size(32)));

inline v8d splat8(double x) noexcept { return v8d{x, x, x, x, x, x, x, x}; }

inline v4d splat4(double x) noexcept { return v4d{x, x, x, x}; }

inline void store8(double* p, v8d v) noexcept { __builtin_memcpy(p, &v, sizeof(v)); }

inline v8d load8(const double* p) noexcept {
  v8d v;
  __builtin_memcpy(&v, p, sizeof(v));
  return v;
}

inline v4d load4(const double* p) noexcept {
  v4d v;
  __builtin_memcpy(&v, p, sizeof(v));
  return v;
}

inline void store4(double* p, v4d v) noexcept { __builtin_memcpy(p, &v, sizeof(v)); }

inline v2d load2(const double* p) noexcept {
  v2d v;
  __builtin_memcpy(&v, p, sizeof(v));
  return v;
}

// Four pairs of doubles as one vector: 3 shuffles (of 4 16-byte loads, for adjacent pairs).
inline v8d join_pairs(v2d a, v2d b, v2d c, v2d d) noexcept {
  const v4d ab = __builtin_shufflevector(a, b, 0, 1, 2, 3);
  const v4d cd = __builtin_shufflevector(c, d, 0, 1, 2, 3);
  return __builtin_shufflevector(ab, cd, 0, 1, 2, 3, 4, 5, 6, 7);
}

// Tree reductions: halves, quarters, pairs (3 shuffles and 3 operations, not 7 serial ones).
inline double max8(v8d v) noexcept {
  const v4d lo = __builtin_shufflevector(v, v, 0, 1, 2, 3);
  const v4d hi = __builtin_shufflevector(v, v, 4, 5, 6, 7);
  const v4d m4 = lo > hi ? lo : hi;
  const v2d a = __builtin_shufflevector(m4, m4, 0, 1);
  const v2d b = __builtin_shufflevector(m4, m4, 2, 3);
  const v2d m2 = a > b ? a : b;
  return m2[0] > m2[1] ? m2[0] : m2[1];
}

// max8() of the 8 lanes lo, hi without forming the 8-lane vector (the narrow targets).
inline double max8(v4d lo, v4d hi) noexcept {
  const v4d m4 = lo > hi ? lo : hi;
  const v2d a = __builtin_shufflevector(m4, m4, 0, 1);
  const v2d b = __builtin_shufflevector(m4, m4, 2, 3);
  const v2d m2 = a > b ? a : b;
  return m2[0] > m2[1] ? m2[0] : m2[1];
}

// Lane j = max8() of row j's lanes, for 4 rows given as m_j = the larger of each row's halves:
// max8()'s tree, transposed (2 lane swaps, 2 unpacks and 3 maxima for 4 rows).
inline v4d max8_rows4(v4d m0, v4d m1, v4d m2, v4d m3) noexcept {
  const v4d p02 = __builtin_shufflevector(m0, m2, 0, 1, 4, 5);
  const v4d q02 = __builtin_shufflevector(m0, m2, 2, 3, 6, 7);
  const v4d p13 = __builtin_shufflevector(m1, m3, 0, 1, 4, 5);
  const v4d q13 = __builtin_shufflevector(m1, m3, 2, 3, 6, 7);
  const v4d v02 = p02 > q02 ? p02 : q02;  // rows 0 and 2: max8()'s pairs a > b ? a : b
  const v4d v13 = p13 > q13 ? p13 : q13;
  const v4d a = __builtin_shufflevector(v02, v13, 0, 4, 2, 6);
  const v4d b = __builtin_shufflevector(v02, v13, 1, 5, 3, 7);
  return a > b ? a : b;
}

inline double sum8(v8d v) noexcept {
  const v4d s4 =
      __builtin_shufflevector(v, v, 0, 1, 2, 3) + __builtin_shufflevector(v, v, 4, 5, 6, 7);
  const v2d s2 = __builtin_shufflevector(s4, s4, 0, 1) + __builtin_shufflevector(s4, s4, 2, 3);
  return s2[0] + s2[1];
}

// sum8() of the 8 lanes lo, hi.
inline double sum8(v4d lo, v4d hi) noexcept {
  const v4d s4 = lo + hi;
  const v2d s2 = __builtin_shufflevector(s4, s4, 0, 1) + __builtin_shufflevector(s4, s4, 2, 3);
  return s2[0] + s2[1];
}

// Sums for actions 0-7 (vector) and 8 (scalar) over corners with theta rows of 9 doubles.
#if FUZZYQ_KERNEL_WIDE
struct Acc9 {
  v8d lanes = {0, 0, 0, 0, 0, 0, 0, 0};
  double last = 0.0;

  void add(double w, const double* row) noexcept {
    lanes = w * load8(row) + lanes;  // fused under -ffp-contract=fast, per lane as madd()
    last = madd(w, row[8], last);
  }
  [[nodiscard]] double lane(std::size_t a) const noexcept { return lanes[a]; }
  [[nodiscard]] double best() const noexcept {
    const double m = max8(lanes);
    return last > m ? last : m;
  }
};
#else
// Without 8-lane registers the lanes are two 4-lane halves by name: g++ keeps a wider vector
// member in memory and moves it through general registers. The same operations per lane, and
// best() the same tree as max8().
struct Acc9 {
  v4d lo = {0, 0, 0, 0};
  v4d hi = {0, 0, 0, 0};
  double last = 0.0;

  void add(double w, const double* row) noexcept {
    const v4d w4{w, w, w, w};
    lo = w4 * load4(row) + lo;
    hi = w4 * load4(row + 4) + hi;
    last = madd(w, row[8], last);
  }
  [[nodiscard]] double lane(std::size_t a) const noexcept { return a < 4 ? lo[a] : hi[a - 4]; }
  [[nodiscard]] double best() const noexcept {
    const double m = max8(lo, hi);
    return last > m ? last : m;
  }
};
#endif

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail

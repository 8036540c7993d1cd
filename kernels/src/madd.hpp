// SPDX-License-Identifier: MIT
#pragma once

// a * b + c, fused where the target has FMA. The fast kernels and their reference twins both call
// this, so they round identically in either build: with -march=native on an FMA machine both fuse,
// without it neither does (and std::fma is not called, which would be a slow libm routine there).
#include <cmath>

namespace fuzzyq::kernels::detail {

#if defined(__FMA__)
inline constexpr bool kFusedMultiplyAdd = true;
inline double madd(double a, double b, double c) noexcept { return std::fma(a, b, c); }
#else
inline constexpr bool kFusedMultiplyAdd = false;
inline double madd(double a, double b, double c) noexcept { return a * b + c; }
#endif

}  // namespace fuzzyq::kernels::detail

// SPDX-License-Identifier: MIT
#pragma once

// a * b + c, fused where the target has FMA. The fast kernels and their reference twins both call
// this, so they round identically in every copy: the avx2 and avx512 copies both fuse, the
// baseline's does not unless its flags have FMA (and no libm fma is called, which would be a slow
// software routine there). target.hpp defines FUZZYQ_KERNEL_FMA.
#include "target.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail {

#if FUZZYQ_KERNEL_FMA
inline double madd(double a, double b, double c) noexcept { return __builtin_fma(a, b, c); }
#else
inline double madd(double a, double b, double c) noexcept { return a * b + c; }
#endif

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail

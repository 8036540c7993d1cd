// SPDX-License-Identifier: MIT
#pragma once

// The CPU target of this copy of the kernels. Every file of kernels/src and kernels/reference that
// holds arithmetic is compiled once per target (kernels/CMakeLists.txt sets
// FUZZYQ_KERNEL_TARGET_ID) into a namespace of its own, fuzzyq::kernels::<target>, and dispatch.cpp
// calls the copy that the CPU runs best (cpu_target.hpp). This is Highway's scheme without
// Highway's vector API: the bodies keep their GCC vector extensions, and the target is a `#pragma
// GCC target` over the code below the point where a kernel file includes this header.
//
// Everything the kernels include from outside is included here, *before* the pragma: a standard
// template instantiated by a kernel then compiles for the baseline in every copy, so the linker may
// keep any copy of it (they are one definition) and no baseline caller can land in an AVX-512 one.
// Only code after this header, in the target's namespace, gets the target's instructions.
// tests/kernels/check_targets.sh checks that from the objects. The copies include no oneTBB
// header: their threads are parallel_blocks.hpp's, compiled once. <immintrin.h>, a quarter of a
// file's compile time before any code, is included by the one file that uses intrinsics.
//
// The preprocessor cannot see a target pragma's instruction sets (g++ lexes the file before it
// applies pragmas), so the code asks FUZZYQ_KERNEL_FMA and FUZZYQ_KERNEL_WIDE, not __FMA__ or
// __AVX512F__.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "fuzzyq/kernels/cell_table.hpp"
#include "fuzzyq/kernels/csr_view.hpp"
#include "fuzzyq/kernels/expected_stencil_view.hpp"
#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/kernels/row_rule.hpp"
#include "fuzzyq/kernels/stencil_corners.hpp"
#include "fuzzyq/kernels/stencil_view.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"

#if !defined(FUZZYQ_KERNEL_TARGET_ID)
#error "kernels/src is compiled once per CPU target: FUZZYQ_KERNEL_TARGET_ID is not set"
#endif

#if FUZZYQ_KERNEL_TARGET_ID == 0
// The compiler's own flags: SSE2 on x86-64 without -march, whatever -march says otherwise.
#define FUZZYQ_KERNEL_TARGET baseline
#if defined(__FMA__)
#define FUZZYQ_KERNEL_FMA 1
#else
#define FUZZYQ_KERNEL_FMA 0
#endif
#if defined(__AVX512F__)
#define FUZZYQ_KERNEL_WIDE 1
#else
#define FUZZYQ_KERNEL_WIDE 0
#endif
#elif FUZZYQ_KERNEL_TARGET_ID == 1
#define FUZZYQ_KERNEL_TARGET avx2
#define FUZZYQ_KERNEL_FMA 1
#define FUZZYQ_KERNEL_WIDE 0
#pragma GCC target("avx2,fma")
#elif FUZZYQ_KERNEL_TARGET_ID == 2
#define FUZZYQ_KERNEL_TARGET avx512
#define FUZZYQ_KERNEL_FMA 1
#define FUZZYQ_KERNEL_WIDE 1
#pragma GCC target("avx512f,avx512dq,avx512vl,avx512bw,avx2,fma")
#else
#error "FUZZYQ_KERNEL_TARGET_ID is 0 (baseline), 1 (avx2) or 2 (avx512)"
#endif

// FUZZYQ_KERNEL_LEAN (CMake sets it for the baseline copy of a library that holds the avx2 and
// avx512 copies too): the general bodies only, the chunked row body for any action count and the
// cell sweep one row at a time, neither split9 nor the 9-action row bodies. That copy runs only on
// a CPU without AVX2 and FMA (or under FUZZYQ_CPU=baseline): the same bits from under a quarter
// of the compile time (docs/DESIGN.md, build flavours). Where the baseline is the only copy it has
// every body.
#if !defined(FUZZYQ_KERNEL_LEAN)
#define FUZZYQ_KERNEL_LEAN 0
#elif FUZZYQ_KERNEL_LEAN && FUZZYQ_KERNEL_TARGET_ID != 0
#error "FUZZYQ_KERNEL_LEAN is for the baseline copy"
#endif

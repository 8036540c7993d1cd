// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <span>

#include "fuzzyq/kernels/stencil_view.hpp"

namespace fuzzyq::kernels {

// How a sweep stores theta (states x actions) in memory.
//   row_major: entry (i, j) at i * actions + j: the library's public layout and the .npy order.
//   split9:    for exactly 9 actions: actions 0-7 of state i at 8 i (one 64-byte line when the
//              buffer is 64-byte aligned), action 8 of all states after them at 8 N + i. A row of 9
//              doubles (72 bytes) crosses a cache line on most loads; split, a corner's actions 0-7
//              are one aligned vector load, and action 8 of the two corners that differ in the last
//              dimension (states i and i + 1) are adjacent, so 16 corners' action-8 values fill two
//              vectors (docs/PERFORMANCE.md).
enum class ThetaLayout { row_major, split9 };

// Whether the split9 bodies apply to the table: 9 actions, 3 to 8 dimensions, a last-dimension
// stride of 1 and no row across a periodic seam (so that corner pairs are adjacent states).
[[nodiscard]] bool split9_fits(const StencilView& table, std::size_t actions);

// Whether the active copy of the kernels (cpu_target.hpp) has the split9 bodies: every copy but the
// baseline of a library that also holds the avx2 and avx512 copies, which has the general bodies
// only (docs/DESIGN.md, build flavours).
[[nodiscard]] bool split9_sweeps_built() noexcept;

// Why a sweep in the split9 layout is refused where split9_sweeps_built() is false.
inline constexpr const char* kNoSplit9 =
    "the active copy of the kernels (the baseline of a build that dispatches: a CPU without AVX2 "
    "and FMA, or FUZZYQ_CPU=baseline) has no split9 body";

// The layout the stencil sweeps are fastest with: split9 where it fits and the active copy has
// it, row_major otherwise.
[[nodiscard]] ThetaLayout preferred_theta_layout(const StencilView& table, std::size_t actions);

// Where entry (state i, action j) of a states x actions table lives in `layout`.
[[nodiscard]] inline std::size_t theta_position(ThetaLayout layout, std::size_t states,
                                                std::size_t actions, std::size_t i,
                                                std::size_t j) noexcept {
  if (layout == ThetaLayout::row_major) return i * actions + j;
  return j < 8 ? i * 8 + j : 8 * states + i;
}

// Copies a row-major table into `layout` and back; from and to must not overlap.
// std::invalid_argument when the sizes disagree or split9 is asked for another count than 9.
void to_theta_layout(ThetaLayout layout, std::size_t actions, std::span<const double> row_major,
                     std::span<double> out);
void from_theta_layout(ThetaLayout layout, std::size_t actions, std::span<const double> in,
                       std::span<double> row_major);

}  // namespace fuzzyq::kernels

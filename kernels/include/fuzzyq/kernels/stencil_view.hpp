// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace fuzzyq::kernels {

// The compact product-grid stencil: for a product of 1-D triangular partitions the next state of
// row r lies in one grid cell, so the row is fully described by the cell's lower-corner state index
// base[r] and one fraction per dimension, frac[r * dims + k] in [0, 1] (the upper weight along
// dimension k). The 2^d corners are base + sum_k b_k * step_k(r) for bits b_k, with weight
// prod_k (b_k ? frac_k : 1 - frac_k). That is 4 + 8 d bytes per row plus the reward, against 12
// bytes per nonzero for CSR.
//
// The step along dimension k is strides[k], except in the seam cell of a periodic dimension, whose
// upper corner is the first center again: there bit k of wrap[r] is set and the step is
// wrap_strides[k] = -(n_k - 1) * strides[k]. Both wrap spans are empty when no dimension is
// periodic; wrap is empty too when no row lies in a seam cell.
//
// Corners are enumerated lexicographically, dimension 0 most significant, so corner pairs (2c,
// 2c + 1) differ in the last dimension, whose stride is 1: their theta rows are adjacent in memory
// (unless the row wraps in that dimension). The engine guarantees that every corner of every row is
// a valid state. An empty terminal span means that no row is terminal.
struct StencilView {
  std::size_t dims = 0;
  std::span<const std::int64_t> strides;       // dims entries
  std::span<const std::int32_t> base;          // rows entries
  std::span<const double> frac;                // rows x dims
  std::span<const double> reward;              // rows entries
  std::span<const std::uint8_t> terminal;      // rows entries, or empty
  std::span<const std::int64_t> wrap_strides;  // dims entries, or empty
  std::span<const std::uint8_t> wrap;          // rows entries (bit k: dimension k), or empty

  [[nodiscard]] std::size_t rows() const noexcept { return reward.size(); }
  [[nodiscard]] bool is_terminal(std::size_t r) const noexcept {
    return !terminal.empty() && terminal[r] != 0;
  }
  [[nodiscard]] std::uint8_t wrap_mask(std::size_t r) const noexcept {
    return wrap.empty() ? std::uint8_t{0} : wrap[r];
  }
  // The step from the lower to the upper corner of row r along dimension k.
  [[nodiscard]] std::int64_t step(std::size_t r, std::size_t k) const noexcept {
    return ((wrap_mask(r) >> k) & 1U) != 0 ? wrap_strides[k] : strides[k];
  }
};

// The largest dimension the stencil kernels are compiled for; the engine uses CSR beyond it. A
// wrap mask holds one bit per dimension, so this is also its width.
inline constexpr std::size_t kMaxStencilDims = 8;

}  // namespace fuzzyq::kernels

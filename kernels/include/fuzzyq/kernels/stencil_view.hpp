// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace fuzzyq::kernels {

// The compact product-grid stencil: for a product of 1-D triangular partitions the next state of
// row r lies in one grid cell, so the row is fully described by the cell's lower-corner state index
// base[r] and one fraction per dimension, frac[r * dims + k] in [0, 1] (the upper weight along
// dimension k). The 2^d corners are base + sum_k b_k * strides[k] for bits b_k, with weight
// prod_k (b_k ? frac_k : 1 - frac_k). That is 4 + 8 d bytes per row plus the reward, against 12
// bytes per nonzero for CSR.
//
// Corners are enumerated lexicographically, dimension 0 most significant, so corner pairs (2c,
// 2c + 1) differ in the last dimension, whose stride is 1: their theta rows are adjacent in memory.
// The engine guarantees base + strides[k] stays a valid state for every k (a point on the upper
// outer center is bracketed by the last interval with fraction 1). An empty terminal span means
// that no row is terminal.
struct StencilView {
  std::size_t dims = 0;
  std::span<const std::int64_t> strides;   // dims entries
  std::span<const std::int32_t> base;      // rows entries
  std::span<const double> frac;            // rows x dims
  std::span<const double> reward;          // rows entries
  std::span<const std::uint8_t> terminal;  // rows entries, or empty

  [[nodiscard]] std::size_t rows() const noexcept { return reward.size(); }
  [[nodiscard]] bool is_terminal(std::size_t r) const noexcept {
    return !terminal.empty() && terminal[r] != 0;
  }
};

// The largest dimension the stencil kernels are compiled for; the engine uses CSR beyond it.
inline constexpr std::size_t kMaxStencilDims = 8;

}  // namespace fuzzyq::kernels

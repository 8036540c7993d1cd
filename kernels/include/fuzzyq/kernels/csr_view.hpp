// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace fuzzyq::kernels {

// A read-only view of a compiled transition table in CSR form: one row per (state i, action j)
// pair, row r = i * actions + j. Row r holds the memberships mu_k(f(x_i, u_j)) of the next state as
// (column k, weight) entries, the reward rho(x_i, u_j), and whether the next state is terminal
// (then the row's value is its reward alone). The kernels assume, and the engine guarantees, that
// row_ptr has rows + 1 entries and every column is a valid state index.
//
// Weights come in double and float: float halves the bytes of the weights (the largest array) at
// the cost of about 1e-7 relative error in each membership.
template <class Weight>
struct CsrViewOf {
  std::span<const std::uint64_t> row_ptr;
  std::span<const std::int32_t> col;
  std::span<const Weight> weight;
  std::span<const double> reward;
  std::span<const std::uint8_t> terminal;

  [[nodiscard]] std::size_t rows() const noexcept { return reward.size(); }
};

using CsrView = CsrViewOf<double>;
using CsrViewFloat = CsrViewOf<float>;

}  // namespace fuzzyq::kernels

// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzzyq/kernels/csr_view.hpp"

namespace fuzzyq {

// The compiled model in the general CSR layout: for every (center x_i, action u_j), row
// r = i * actions + j holds the memberships of f(x_i, u_j) as a sparse row (at most 2^d entries,
// exact zeros dropped), the reward rho(x_i, u_j) and whether f(x_i, u_j) is terminal. It is all a
// solver needs: the model is not called again while solving. Any normalized partition can be
// stored this way; for products of triangular partitions StencilTable is about 4x smaller.
template <class Weight>
class CsrTable {
 public:
  // Checks the CSR structure (sizes, monotone row_ptr, columns in range, finite weights and
  // rewards) and throws std::invalid_argument on the first violation.
  CsrTable(std::size_t states, std::size_t actions, std::vector<std::uint64_t> row_ptr,
           std::vector<std::int32_t> col, std::vector<Weight> weight, std::vector<double> reward,
           std::vector<std::uint8_t> terminal);

  [[nodiscard]] std::size_t states() const noexcept { return states_; }
  [[nodiscard]] std::size_t actions() const noexcept { return actions_; }
  [[nodiscard]] std::size_t rows() const noexcept { return reward_.size(); }
  [[nodiscard]] std::size_t nonzeros() const noexcept { return col_.size(); }
  // Bytes held by the arrays (what the sweeps stream), not counting theta.
  [[nodiscard]] std::size_t bytes() const noexcept;

  [[nodiscard]] kernels::CsrViewOf<Weight> view() const noexcept;

  [[nodiscard]] const std::vector<std::uint64_t>& row_ptr() const noexcept { return row_ptr_; }
  [[nodiscard]] const std::vector<std::int32_t>& col() const noexcept { return col_; }
  [[nodiscard]] const std::vector<Weight>& weight() const noexcept { return weight_; }
  [[nodiscard]] const std::vector<double>& reward() const noexcept { return reward_; }
  [[nodiscard]] const std::vector<std::uint8_t>& terminal() const noexcept { return terminal_; }

 private:
  std::size_t states_;
  std::size_t actions_;
  std::vector<std::uint64_t> row_ptr_;
  std::vector<std::int32_t> col_;
  std::vector<Weight> weight_;
  std::vector<double> reward_;
  std::vector<std::uint8_t> terminal_;
};

extern template class CsrTable<double>;
extern template class CsrTable<float>;

using TransitionTable = CsrTable<double>;
using TransitionTableFloat = CsrTable<float>;

}  // namespace fuzzyq

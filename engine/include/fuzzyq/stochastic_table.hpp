// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzzyq/kernels/expected_stencil_view.hpp"
#include "fuzzyq/stencil_table.hpp"

namespace fuzzyq {

// The compiled model of a stochastic system (Model::noise): every row r = i * actions + j is K
// sub-rows, one per node s of the disturbances, each a deterministic stencil row of its own (the
// cell of f(x_i, u_j, w_s), its reward and terminal flag), and the node's probability p_s. The
// sub-rows are node-major, sub-row s * rows() + r, so node s's are a deterministic table and the
// Jacobi sweep runs each by the deterministic body of its shape. The sweeps take the expectation
// over the sub-rows, the maximum inside it (kernels::ExpectedStencilView). A sub-row costs what a
// deterministic row does (4 + 8 d bytes and the reward); the K probabilities are shared.
class StochasticTable {
 public:
  // `sub_rows` holds the sub-rows as a stencil table of the same states and actions x K columns, a
  // shape that only sizes it: its row s * rows() + i * actions + j is row (i, j) at node s. Throws
  // std::invalid_argument when its columns are not actions x K, or a probability is not finite and
  // positive, or they do not sum to 1 within kProbabilitySumTolerance (fuzzyq/noise.hpp).
  StochasticTable(std::size_t actions, StencilTable sub_rows, std::vector<double> probability);

  [[nodiscard]] std::size_t states() const noexcept { return sub_.states(); }
  [[nodiscard]] std::size_t actions() const noexcept { return actions_; }
  [[nodiscard]] std::size_t rows() const noexcept { return sub_.states() * actions_; }
  [[nodiscard]] std::size_t samples() const noexcept { return probability_.size(); }
  [[nodiscard]] std::size_t dims() const noexcept { return sub_.dims(); }
  [[nodiscard]] std::size_t bytes() const noexcept;
  [[nodiscard]] kernels::ExpectedStencilView view() const noexcept;

  [[nodiscard]] const StencilTable& sub_rows() const noexcept { return sub_; }
  [[nodiscard]] const std::vector<double>& probability() const noexcept { return probability_; }
  // The sub-rows' terminal flags (empty: none is terminal).
  [[nodiscard]] const std::vector<std::uint8_t>& terminal() const noexcept {
    return sub_.terminal();
  }

 private:
  std::size_t actions_;
  StencilTable sub_;
  std::vector<double> probability_;
};

}  // namespace fuzzyq

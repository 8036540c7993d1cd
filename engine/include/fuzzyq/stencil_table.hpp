// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzzyq/kernels/stencil_view.hpp"
#include "fuzzyq/product_partition.hpp"

namespace fuzzyq {

// The strides of a partition's grid (StencilView::strides) and, when a dimension is periodic, the
// step across each dimension's seam (StencilView::wrap_strides: the seam cell's upper corner is
// center 0 again, n - 1 centers below its lower one; empty without a periodic dimension).
struct StencilStrides {
  std::vector<std::int64_t> strides;
  std::vector<std::int64_t> wrap_strides;
};
[[nodiscard]] StencilStrides stencil_strides(const ProductPartition& part);

// The compiled model in the compact product-grid layout (kernels::StencilView says how a row is
// encoded): per row the lower-corner state of the next state's grid cell and one fraction per
// dimension, instead of 2^d explicit (state, weight) pairs. For the paper's 4-D state that is 44
// bytes per row against 150-220 for CSR, and the sweeps are bound by those bytes.
class StencilTable {
 public:
  // Checks sizes, that every corner of every row is a valid state, that the fractions are in
  // [0, 1], the rewards finite and the flags 0 or 1; throws std::invalid_argument on the first
  // violation. An empty `terminal` means no row is terminal. `wrap_strides` and `wrap` describe the
  // rows across a periodic seam (kernels::StencilView); both empty when there are none.
  StencilTable(std::size_t states, std::size_t actions, std::vector<std::int64_t> strides,
               std::vector<std::int32_t> base, std::vector<double> frac, std::vector<double> reward,
               std::vector<std::uint8_t> terminal, std::vector<std::int64_t> wrap_strides = {},
               std::vector<std::uint8_t> wrap = {});

  [[nodiscard]] std::size_t states() const noexcept { return states_; }
  [[nodiscard]] std::size_t actions() const noexcept { return actions_; }
  [[nodiscard]] std::size_t rows() const noexcept { return reward_.size(); }
  [[nodiscard]] std::size_t dims() const noexcept { return strides_.size(); }
  [[nodiscard]] std::size_t bytes() const noexcept;
  [[nodiscard]] kernels::StencilView view() const noexcept;

  [[nodiscard]] const std::vector<std::int32_t>& base() const noexcept { return base_; }
  [[nodiscard]] const std::vector<double>& frac() const noexcept { return frac_; }
  [[nodiscard]] const std::vector<double>& reward() const noexcept { return reward_; }
  [[nodiscard]] const std::vector<std::int64_t>& strides() const noexcept { return strides_; }
  [[nodiscard]] const std::vector<std::uint8_t>& terminal() const noexcept { return terminal_; }
  [[nodiscard]] const std::vector<std::int64_t>& wrap_strides() const noexcept {
    return wrap_strides_;
  }
  [[nodiscard]] const std::vector<std::uint8_t>& wrap() const noexcept { return wrap_; }

 private:
  std::size_t states_;
  std::size_t actions_;
  std::vector<std::int64_t> strides_;
  std::vector<std::int32_t> base_;
  std::vector<double> frac_;
  std::vector<double> reward_;
  std::vector<std::uint8_t> terminal_;
  std::vector<std::int64_t> wrap_strides_;
  std::vector<std::uint8_t> wrap_;
};

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#include "fuzzyq/stencil_table.hpp"

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>

namespace fuzzyq {

StencilTable::StencilTable(std::size_t states, std::size_t actions,
                           std::vector<std::int64_t> strides, std::vector<std::int32_t> base,
                           std::vector<double> frac, std::vector<double> reward,
                           std::vector<std::uint8_t> terminal)
    : states_(states),
      actions_(actions),
      strides_(std::move(strides)),
      base_(std::move(base)),
      frac_(std::move(frac)),
      reward_(std::move(reward)),
      terminal_(std::move(terminal)) {
  const std::size_t rows = states_ * actions_;
  const std::size_t d = strides_.size();
  if (d == 0 || d > kernels::kMaxStencilDims) {
    throw std::invalid_argument(fmt::format("a stencil table needs 1 to {} dimensions, got {}",
                                            kernels::kMaxStencilDims, d));
  }
  if (base_.size() != rows || reward_.size() != rows || frac_.size() != rows * d ||
      (!terminal_.empty() && terminal_.size() != rows)) {
    throw std::invalid_argument(
        fmt::format("stencil table sizes disagree: {} rows, {} bases, {} fractions for {} "
                    "dimensions, {} rewards, "
                    "{} terminal flags",
                    rows, base_.size(), frac_.size(), d, reward_.size(), terminal_.size()));
  }
  std::int64_t reach = 0;  // the farthest corner from the base
  for (std::int64_t s : strides_) reach += s;
  for (std::size_t r = 0; r < rows; ++r) {
    if (base_[r] < 0 || static_cast<std::size_t>(base_[r] + reach) >= states_) {
      throw std::invalid_argument(fmt::format(
          "stencil row {}: base state {} puts a corner outside {} states", r, base_[r], states_));
    }
    if (!std::isfinite(reward_[r])) {
      throw std::invalid_argument(fmt::format("stencil row {} has reward {}", r, reward_[r]));
    }
    for (std::size_t k = 0; k < d; ++k) {
      const double f = frac_[r * d + k];
      if (!(f >= 0.0 && f <= 1.0)) {
        throw std::invalid_argument(fmt::format("stencil row {}: fraction {} is {}", r, k, f));
      }
    }
  }
}

std::size_t StencilTable::bytes() const noexcept {
  return strides_.size() * sizeof(std::int64_t) + base_.size() * sizeof(std::int32_t) +
         frac_.size() * sizeof(double) + reward_.size() * sizeof(double) + terminal_.size();
}

kernels::StencilView StencilTable::view() const noexcept {
  return {strides_.size(), strides_, base_, frac_, reward_, terminal_};
}

}  // namespace fuzzyq

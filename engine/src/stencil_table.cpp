// SPDX-License-Identifier: MIT
#include "fuzzyq/stencil_table.hpp"

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>

namespace fuzzyq {

StencilStrides stencil_strides(const ProductPartition& part) {
  StencilStrides out;
  bool periodic = false;
  for (std::size_t k = 0; k < part.dims(); ++k) {
    out.strides.push_back(static_cast<std::int64_t>(part.stride(k)));
    periodic = periodic || part.dim(k).is_periodic();
  }
  if (periodic) {
    for (std::size_t k = 0; k < part.dims(); ++k) {
      out.wrap_strides.push_back(-static_cast<std::int64_t>(part.dim(k).size() - 1) *
                                 out.strides[k]);
    }
  }
  return out;
}

StencilTable::StencilTable(std::size_t states, std::size_t actions,
                           std::vector<std::int64_t> strides, std::vector<std::int32_t> base,
                           std::vector<double> frac, std::vector<double> reward,
                           std::vector<std::uint8_t> terminal,
                           std::vector<std::int64_t> wrap_strides, std::vector<std::uint8_t> wrap)
    : states_(states),
      actions_(actions),
      strides_(std::move(strides)),
      base_(std::move(base)),
      frac_(std::move(frac)),
      reward_(std::move(reward)),
      terminal_(std::move(terminal)),
      wrap_strides_(std::move(wrap_strides)),
      wrap_(std::move(wrap)) {
  const std::size_t rows = states_ * actions_;
  const std::size_t d = strides_.size();
  if (states_ == 0 || actions_ == 0) {
    throw std::invalid_argument(
        fmt::format("a stencil table needs states and actions, got {} x {}", states_, actions_));
  }
  if (d == 0 || d > kernels::kMaxStencilDims) {
    throw std::invalid_argument(fmt::format("a stencil table needs 1 to {} dimensions, got {}",
                                            kernels::kMaxStencilDims, d));
  }
  if (base_.size() != rows || reward_.size() != rows || frac_.size() != rows * d ||
      (!terminal_.empty() && terminal_.size() != rows) ||
      (!wrap_strides_.empty() && wrap_strides_.size() != d) ||
      (!wrap_.empty() && (wrap_.size() != rows || wrap_strides_.empty()))) {
    throw std::invalid_argument(
        fmt::format("stencil table sizes disagree: {} rows, {} bases, {} fractions for {} "
                    "dimensions, {} rewards, {} terminal flags, {} wrap strides, {} wrap masks",
                    rows, base_.size(), frac_.size(), d, reward_.size(), terminal_.size(),
                    wrap_strides_.size(), wrap_.size()));
  }
  const kernels::StencilView v = view();
  const auto n = static_cast<std::int64_t>(states_);
  for (std::size_t r = 0; r < rows; ++r) {
    // The corners span [base + sum of the negative steps, base + sum of the positive ones].
    std::int64_t low = base_[r], high = base_[r];
    for (std::size_t k = 0; k < d; ++k) {
      const std::int64_t s = v.step(r, k);
      (s < 0 ? low : high) += s;
    }
    if (!wrap_.empty() && (wrap_[r] >> d) != 0) {
      throw std::invalid_argument(
          fmt::format("stencil row {}: wrap mask {} names a dimension beyond {}", r, wrap_[r], d));
    }
    if (low < 0 || high >= n) {
      throw std::invalid_argument(
          fmt::format("stencil row {}: base state {} puts a corner outside {} states (corners span "
                      "{} to {})",
                      r, base_[r], states_, low, high));
    }
    if (!std::isfinite(reward_[r])) {
      throw std::invalid_argument(fmt::format("stencil row {} has reward {}", r, reward_[r]));
    }
    if (!terminal_.empty() && terminal_[r] > 1) {
      throw std::invalid_argument(
          fmt::format("stencil row {} has terminal flag {} (0 or 1)", r, terminal_[r]));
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
         frac_.size() * sizeof(double) + reward_.size() * sizeof(double) + terminal_.size() +
         wrap_strides_.size() * sizeof(std::int64_t) + wrap_.size();
}

kernels::StencilView StencilTable::view() const noexcept {
  return {strides_.size(), strides_, base_, frac_, reward_, terminal_, wrap_strides_, wrap_};
}

}  // namespace fuzzyq

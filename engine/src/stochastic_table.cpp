// SPDX-License-Identifier: MIT
#include "fuzzyq/stochastic_table.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numeric>
#include <stdexcept>

#include "fuzzyq/noise.hpp"

namespace fuzzyq {

StochasticTable::StochasticTable(std::size_t actions, StencilTable sub_rows,
                                 std::vector<double> probability)
    : actions_(actions), sub_(std::move(sub_rows)), probability_(std::move(probability)) {
  const std::size_t k = probability_.size();
  if (actions_ == 0 || k == 0 || sub_.actions() != actions_ * k) {
    throw std::invalid_argument(fmt::format(
        "a stochastic table of {} actions and {} disturbance nodes needs {} sub-rows a state, got "
        "{}",
        actions_, k, actions_ * k, sub_.actions()));
  }
  for (std::size_t s = 0; s < k; ++s) {
    if (!std::isfinite(probability_[s]) || !(probability_[s] > 0.0)) {
      throw std::invalid_argument(
          fmt::format("stochastic table: node {} has probability {}, not a positive number", s,
                      probability_[s]));
    }
  }
  const double sum = std::accumulate(probability_.begin(), probability_.end(), 0.0);
  if (!(std::abs(sum - 1.0) <= kProbabilitySumTolerance)) {
    throw std::invalid_argument(
        fmt::format("stochastic table: the {} node probabilities sum to {:.17g}, not 1 within {:g}",
                    k, sum, kProbabilitySumTolerance));
  }
}

std::size_t StochasticTable::bytes() const noexcept {
  return sub_.bytes() + probability_.size() * sizeof(double);
}

kernels::ExpectedStencilView StochasticTable::view() const noexcept {
  return {sub_.view(), probability_};
}

}  // namespace fuzzyq

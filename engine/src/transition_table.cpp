// SPDX-License-Identifier: MIT
#include "fuzzyq/transition_table.hpp"

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace fuzzyq {

template <class Weight>
CsrTable<Weight>::CsrTable(std::size_t states, std::size_t actions,
                           std::vector<std::uint64_t> row_ptr, std::vector<std::int32_t> col,
                           std::vector<Weight> weight, std::vector<double> reward,
                           std::vector<std::uint8_t> terminal)
    : states_(states),
      actions_(actions),
      row_ptr_(std::move(row_ptr)),
      col_(std::move(col)),
      weight_(std::move(weight)),
      reward_(std::move(reward)),
      terminal_(std::move(terminal)) {
  const std::size_t rows = states_ * actions_;
  if (states_ == 0 || actions_ == 0) {
    throw std::invalid_argument(
        fmt::format("a transition table needs states and actions, got {} x {}", states_, actions_));
  }
  if (reward_.size() != rows || terminal_.size() != rows || row_ptr_.size() != rows + 1) {
    throw std::invalid_argument(fmt::format(
        "transition table sizes disagree: {} x {} = {} rows, but {} rewards, {} terminal flags and "
        "{} row pointers",
        states_, actions_, rows, reward_.size(), terminal_.size(), row_ptr_.size()));
  }
  if (col_.size() != weight_.size() || row_ptr_.front() != 0 || row_ptr_.back() != col_.size()) {
    throw std::invalid_argument(
        fmt::format("transition table has {} columns, {} weights, row pointers from {} to {}",
                    col_.size(), weight_.size(), row_ptr_.front(), row_ptr_.back()));
  }
  for (std::size_t r = 0; r < rows; ++r) {
    if (row_ptr_[r + 1] < row_ptr_[r]) {
      throw std::invalid_argument(fmt::format("transition table row {} ends before it starts", r));
    }
    if (!std::isfinite(reward_[r])) {
      throw std::invalid_argument(
          fmt::format("transition table row {} has reward {}", r, reward_[r]));
    }
  }
  for (std::size_t k = 0; k < col_.size(); ++k) {
    if (col_[k] < 0 || static_cast<std::size_t>(col_[k]) >= states_) {
      throw std::invalid_argument(
          fmt::format("transition table entry {} names state {} of {}", k, col_[k], states_));
    }
    if (!(static_cast<double>(weight_[k]) >= 0.0) ||
        !std::isfinite(static_cast<double>(weight_[k]))) {
      throw std::invalid_argument(fmt::format(
          "transition table entry {} has weight {} (weights are memberships: finite, >= 0)", k,
          weight_[k]));
    }
  }
  // Each row's weights are the memberships of its next state, which sum to 1 (eq. 3); a terminal
  // row may also have none. The tolerance covers the rounding of the products and of float weights.
  const double tolerance = std::is_same_v<Weight, float> ? 1e-5 : 1e-9;
  for (std::size_t r = 0; r < rows; ++r) {
    if (terminal_[r] > 1) {
      throw std::invalid_argument(
          fmt::format("transition table row {} has terminal flag {} (0 or 1)", r, terminal_[r]));
    }
    double sum = 0.0;
    for (std::uint64_t k = row_ptr_[r]; k < row_ptr_[r + 1]; ++k)
      sum += static_cast<double>(weight_[k]);
    const bool empty_terminal = terminal_[r] == 1 && row_ptr_[r] == row_ptr_[r + 1];
    if (!empty_terminal && std::abs(sum - 1.0) > tolerance) {
      throw std::invalid_argument(
          fmt::format("transition table row {}: its weights sum to {:.17g}, not 1 (to within {:g})",
                      r, sum, tolerance));
    }
  }
}

template <class Weight>
std::size_t CsrTable<Weight>::bytes() const noexcept {
  return row_ptr_.size() * sizeof(std::uint64_t) + col_.size() * sizeof(std::int32_t) +
         weight_.size() * sizeof(Weight) + reward_.size() * sizeof(double) +
         terminal_.size() * sizeof(std::uint8_t);
}

template <class Weight>
kernels::CsrViewOf<Weight> CsrTable<Weight>::view() const noexcept {
  return {row_ptr_, col_, weight_, reward_, terminal_};
}

template class CsrTable<double>;
template class CsrTable<float>;

}  // namespace fuzzyq

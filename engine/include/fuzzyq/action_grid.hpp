// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace fuzzyq {

// A discrete action set U_0 = {u_1, ..., u_M} built as the cartesian product of per-dimension
// value lists (the paper's {-1, 0, 1} x {-1, 0, 1}). Actions are numbered lexicographically, the
// last dimension fastest; that is the column order of theta.
class ActionGrid {
 public:
  // Every dimension needs at least one finite value; duplicates within a dimension are refused.
  explicit ActionGrid(std::vector<std::vector<double>> values);

  [[nodiscard]] std::size_t dims() const noexcept { return values_.size(); }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] const std::vector<std::vector<double>>& values() const noexcept { return values_; }

  void action(std::size_t j, std::span<double> out) const;
  [[nodiscard]] std::vector<double> action(std::size_t j) const;

 private:
  std::vector<std::vector<double>> values_;
  std::size_t size_ = 1;
};

}  // namespace fuzzyq

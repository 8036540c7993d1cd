// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace fuzzyq {

// A discrete-time linear system x_{k+1} = A x_k + B u_k (row-major n x n and n x m matrices).
struct DiscreteLinearSystem {
  std::size_t n = 0;
  std::size_t m = 0;
  std::vector<double> a;
  std::vector<double> b;

  // next = A x + B u.
  void step(std::span<const double> x, std::span<const double> u, std::span<double> next) const;
};

// The exact zero-order-hold discretization of x' = A x + B u over ts: the matrix exponential of
// [[A, B], [0, 0]] ts is [[A_d, B_d], [0, I]] (Eigen's MatrixFunctions). a is n x n and b n x m,
// row-major; std::invalid_argument when their sizes disagree or a value is not finite.
[[nodiscard]] DiscreteLinearSystem zero_order_hold(std::span<const double> a,
                                                   std::span<const double> b, std::size_t n,
                                                   std::size_t m, double ts);

}  // namespace fuzzyq

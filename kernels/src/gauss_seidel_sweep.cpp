// SPDX-License-Identifier: MIT
#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"

#include <algorithm>

#include "row_backup.hpp"

namespace fuzzyq::kernels {

double gauss_seidel_sweep(const CsrView& table, std::size_t actions, double gamma,
                          std::span<double> theta) {
  detail::ActionScratch acc(actions);
  double change = 0.0;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const double value = detail::row_backup(table, actions, gamma, theta.data(), r, acc.data());
    change = std::max(change, detail::abs_diff(value, theta[r]));
    theta[r] = value;
  }
  return change;
}

}  // namespace fuzzyq::kernels

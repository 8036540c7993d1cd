// SPDX-License-Identifier: MIT
#include "fuzzyq/kernels/greedy_actions.hpp"

namespace fuzzyq::kernels {

void greedy_actions_reference(std::span<const double> theta, std::size_t actions,
                              std::span<std::int32_t> best) {
  for (std::size_t i = 0; i < best.size(); ++i) {
    std::int32_t arg = 0;
    double top = theta[i * actions];
    for (std::size_t j = 1; j < actions; ++j) {
      if (theta[i * actions + j] > top) {  // strict: ties stay with the lowest index
        top = theta[i * actions + j];
        arg = static_cast<std::int32_t>(j);
      }
    }
    best[i] = arg;
  }
}

}  // namespace fuzzyq::kernels

// SPDX-License-Identifier: MIT
#include "fuzzyq/kernels/greedy_actions.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace fuzzyq::kernels {

void greedy_actions(std::span<const double> theta, std::size_t actions,
                    std::span<std::int32_t> best) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, best.size(), 8192),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        const double* row = theta.data() + i * actions;
                        std::size_t arg = 0;
                        for (std::size_t j = 1; j < actions; ++j) arg = row[j] > row[arg] ? j : arg;
                        best[i] = static_cast<std::int32_t>(arg);
                      }
                    });
}

}  // namespace fuzzyq::kernels

// SPDX-License-Identifier: MIT
#include "fuzzyq/kernels/jacobi_sweep.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <algorithm>

#include "row_backup.hpp"

namespace fuzzyq::kernels {

double jacobi_sweep(const CsrView& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next) {
  // 4096 rows per block: large enough that scheduling is noise, small enough to balance two cores
  // on the paper's 6561-row table. The max reduction is exact, so the order blocks combine in does
  // not change the result.
  constexpr std::size_t kGrain = 4096;
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, table.rows(), kGrain), 0.0,
      [&](const tbb::blocked_range<std::size_t>& range, double change) {
        detail::ActionScratch acc(actions);
        for (std::size_t r = range.begin(); r != range.end(); ++r) {
          const double value =
              detail::row_backup(table, actions, gamma, theta.data(), r, acc.data());
          change = std::max(change, detail::abs_diff(value, theta[r]));
          theta_next[r] = value;
        }
        return change;
      },
      [](double a, double b) { return std::max(a, b); });
}

}  // namespace fuzzyq::kernels

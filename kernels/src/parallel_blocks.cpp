// SPDX-License-Identifier: MIT
#include "parallel_blocks.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_group.h>
#include <algorithm>

namespace fuzzyq::kernels::detail {

double parallel_block_max(std::size_t begin, std::size_t end, std::size_t grain, BlockMax block,
                          const void* context) {
  // The max reduction is exact, so the order in which blocks combine does not change the result.
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(begin, end, grain), 0.0,
      [&](const tbb::blocked_range<std::size_t>& range, double change) {
        return std::max(change, block(context, range.begin(), range.end()));
      },
      [](double a, double b) { return std::max(a, b); });
}

void parallel_each_index(std::size_t n, EachIndex each, const void* context) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) each(context, i);
                    });
}

bool task_group_cancelling() noexcept { return tbb::is_current_task_group_canceling(); }

}  // namespace fuzzyq::kernels::detail

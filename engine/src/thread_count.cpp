// SPDX-License-Identifier: MIT
#include "fuzzyq/thread_count.hpp"

#include <spdlog/logger.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "fuzzyq/log.hpp"
#include "fuzzyq/solver_options.hpp"

namespace fuzzyq {

int usable_threads(int requested, bool blocks, std::string_view name) {
  const int cores = tbb::info::default_concurrency();
  if (requested <= cores || requested > kMaxThreads) return requested;
  if (blocks) {
    logger()->warn(
        "{} {} is more than the {} cores here: block Gauss-Seidel keeps {} blocks (its result "
        "depends on their number), and the cores are oversubscribed",
        name, requested, cores, requested);
    return requested;
  }
  logger()->warn(
      "{} {} is more than the {} cores here: using {} (more threads than cores only slow the work "
      "down; every result is the same)",
      name, requested, cores, cores);
  return cores;
}

struct ThreadCap::Control {
  tbb::global_control control;
};

ThreadCap::ThreadCap(int threads) {
  const auto cap = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  if (threads <= 0 || threads > kMaxThreads || static_cast<std::size_t>(threads) <= cap) return;
  control_.reset(new Control{tbb::global_control(tbb::global_control::max_allowed_parallelism,
                                                 static_cast<std::size_t>(threads))});
}

ThreadCap::~ThreadCap() = default;

}  // namespace fuzzyq

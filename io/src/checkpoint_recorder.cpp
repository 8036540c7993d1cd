// SPDX-License-Identifier: MIT
#include "fuzzyq/checkpoint_recorder.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>
#include <utility>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/log.hpp"

namespace fuzzyq {

int checkpoint_threads(Variant variant, const SolverOptions& options) {
  if (!is_block(variant)) return 1;
  return static_cast<int>(block_count(variant, options, std::numeric_limits<std::size_t>::max()));
}

std::vector<SolveStart> checkpoint_starts(const std::vector<CheckpointEntry>& entries,
                                          const std::vector<Variant>& variants,
                                          const std::vector<int>& threads, std::string_view origin,
                                          std::string_view blocks_flag) {
  std::vector<SolveStart> starts;
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const auto it = std::find_if(entries.begin(), entries.end(), [&](const CheckpointEntry& e) {
      return e.variant == variants[k];
    });
    if (it == entries.end()) {
      throw InputError(
          fmt::format("{} holds no state of variant {}", origin, to_string(variants[k])));
    }
    if (is_block(variants[k]) && it->threads != threads[k]) {
      throw InputError(fmt::format(
          "{}: {} ran with {} blocks and must resume with as many ({} {}), not {}", origin,
          to_string(variants[k]), it->threads, blocks_flag, it->threads, threads[k]));
    }
    logger()->info("{} resumes after sweep {}", to_string(variants[k]), it->start.iterations);
    starts.push_back(it->start);
  }
  return starts;
}

CheckpointRecorder::CheckpointRecorder(std::filesystem::path dir, double every_seconds,
                                       const Problem& problem, const SolverOptions& options,
                                       const std::vector<Variant>& variants,
                                       const std::vector<SolveStart>& starts,
                                       const std::vector<int>& threads,
                                       std::function<bool()> stop_requested)
    : dir_(std::move(dir)),
      every_(every_seconds),
      problem_(problem),
      options_(options),
      order_(variants),
      stop_requested_(std::move(stop_requested)),
      last_write_(std::chrono::steady_clock::now()) {
  for (std::size_t k = 0; k < variants.size(); ++k) {
    Progress& v = state_[variants[k]];
    v.threads = threads[k];
    if (k < starts.size()) {
      v.deltas = starts[k].deltas;
      // A snapshot holds theta, hundreds of megabytes on a large grid: kept only to be written.
      if (!dir_.empty()) v.snapshot = starts[k];
    }
  }
}

IterationObserver CheckpointRecorder::observe(IterationObserver inner) {
  return [this, inner = std::move(inner)](const IterationReport& r) {
    const bool stopping = stop_requested_ && stop_requested_();
    ObserverAction action = inner ? inner(r) : ObserverAction::proceed;
    if (stopping) action = ObserverAction::stop;
    const std::lock_guard lock(mutex_);
    Progress& v = state_.at(r.variant);
    v.deltas.push_back(r.delta);
    const auto now = std::chrono::steady_clock::now();
    if (!dir_.empty() && !stopping &&
        std::chrono::duration<double>(now - last_write_).count() >= every_) {
      v.snapshot = SolveStart{r.theta(), r.iteration, v.deltas};
      v.snapshot.value_order.assign(r.value_order.begin(), r.value_order.end());
      write_locked();
      last_write_ = now;
    }
    return action;
  };
}

void CheckpointRecorder::write_locked() {
  std::vector<CheckpointEntry> entries;
  for (Variant v : order_) entries.push_back({v, state_.at(v).threads, state_.at(v).snapshot});
  write_checkpoint(dir_, problem_, options_, entries);
  logger()->debug("checkpoint written to {}", dir_.string());
}

void CheckpointRecorder::finish(const std::vector<SolveResult>& results) {
  const std::lock_guard lock(mutex_);
  for (const SolveResult& r : results) {
    Progress& v = state_.at(r.variant);
    if (!dir_.empty()) v.snapshot = continue_from(r);
    v.deltas = r.deltas;
  }
  if (!dir_.empty()) write_locked();
}

std::string CheckpointRecorder::where() {
  const std::lock_guard lock(mutex_);
  std::string out;
  for (Variant v : order_) {
    out += fmt::format("{}{} after sweep {}", out.empty() ? "" : ", ", to_string(v),
                       state_.at(v).deltas.size());
  }
  return out;
}

}  // namespace fuzzyq

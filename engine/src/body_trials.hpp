// SPDX-License-Identifier: MIT
#pragma once

// The sweep plan's measurement within a solve (fuzzyq/sweep_plan.hpp): after sweep 1, whether
// the estimate's body is worth timing against the others (the solve is long enough for the trials
// to pay), then the trials as the solve's own sweeps, the winner kept for the rest, recorded in the
// plan and kept as wisdom. Every body gives the same bits, so none of this changes a result.

#include <fmt/format.h>

#include <optional>
#include <string>
#include <vector>

#include "fuzzyq/log.hpp"
#include "fuzzyq/plan_wisdom.hpp"
#include "fuzzyq/solver.hpp"
#include "sweep_planner.hpp"
#include "sweep_setup.hpp"

namespace fuzzyq::detail {

class BodyTrials {
 public:
  BodyTrials(SweepSetup& setup, const SolverOptions& options, Variant variant)
      : s_(setup), options_(options), variant_(variant) {}

  // The body the next sweep runs, when the trials change it.
  [[nodiscard]] std::optional<Body> before_sweep() const {
    return trials_ ? trials_->next() : std::nullopt;
  }

  // After each sweep: its change and seconds, and the sweeps done so far. Returns the body to
  // keep once the trials have decided.
  std::optional<Body> after_sweep(int swept, double change, double took, bool converged,
                                  int iterations) {
    if (trials_ && trials_->next()) {
      trials_->record(took);
      if (!trials_->decided()) return std::nullopt;
      s_.body = trials_->winner();
      SweepPlan& plan = s_.plan;
      plan.decided_by = "measure";
      const auto untried = plan.why.find("; cells not tried");
      plan.why = "the fastest by its best sweep, timed on the solve's own sweeps 2 to " +
                 std::to_string(iterations) +
                 (untried == std::string::npos ? std::string() : plan.why.substr(untried));
      plan.measured = trials_->timings();
      remember_plan(s_.wisdom_key, {std::string(body_name(s_.body)), plan.measured});
      return s_.body;
    }
    if (s_.may_measure && swept == 1 && !converged) start_trials(change, iterations);
    return std::nullopt;
  }

  // When the solve ended before the trials decided: the record says so.
  void finish() {
    if (trials_ && !trials_->decided()) {
      s_.plan.decided_by = "measure";
      s_.plan.why = "the solve ended during the trials; the body of its last sweep";
      s_.plan.measured = trials_->timings();
    }
  }

 private:
  // After the first sweep (untimed: it touches the buffers first) the candidates are timed when
  // the solve is long enough to pay for it.
  void start_trials(double change, int iterations) {
    const int left = estimated_sweeps_left(change, stop_delta(options_), options_.gamma,
                                           options_.max_iter - iterations);
    logger()->debug("{}: about {} sweeps left after the first (the planner's estimate)",
                    to_string(variant_), left);
    const bool always = options_.plan == PlanMode::measure;
    std::vector<Body> others;
    if (always || left >= kMeasureRowsFromSweeps) {
      others.push_back(kRows);
      if (s_.split9_fits) others.push_back(kSplit9);
    }
    if (always || s_.body == kCells || left >= kMeasureCellsFromSweeps) others.push_back(kCells);
    std::string& why = s_.plan.why;
    if (others.empty() || (others.size() == 1 && others[0] == s_.body)) {
      why += left >= kMeasureRowsFromSweeps
                 ? fmt::format(
                       "; not measured: the only other order is the cells, and about {} sweeps "
                       "left are fewer than the {} that would pay for building them",
                       left, kMeasureCellsFromSweeps)
                 : fmt::format(
                       "; not measured: about {} sweeps left, fewer than the {} that would pay "
                       "for timing another order",
                       left, kMeasureRowsFromSweeps);
      return;
    }
    if (!always && s_.body != kCells && left < kMeasureCellsFromSweeps) {
      why += fmt::format(
          "; cells not tried: about {} sweeps left, fewer than the {} that would pay for "
          "building them",
          left, kMeasureCellsFromSweeps);
    }
    trials_.emplace(s_.body, others);
  }

  SweepSetup& s_;
  const SolverOptions& options_;
  Variant variant_;
  std::optional<PlanTrials> trials_;
};

}  // namespace fuzzyq::detail

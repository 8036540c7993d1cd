// SPDX-License-Identifier: MIT
#include "fuzzyq/sweep_loop.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <tuple>

#include "fuzzyq/errors.hpp"

namespace fuzzyq {

void check_start(const StartView& start, std::size_t rows) {
  if (start.iterations < 0 || static_cast<std::size_t>(start.iterations) != start.deltas.size()) {
    throw std::invalid_argument(
        fmt::format("a resumed solve needs one delta per sweep done: {} sweeps, {} deltas",
                    start.iterations, start.deltas.size()));
  }
  if (start.iterations > 0 && start.theta.empty()) {
    throw std::invalid_argument("a resumed solve needs the theta it stopped at");
  }
  if (start.theta.empty()) return;
  if (start.theta.size() != rows) {
    throw std::invalid_argument(
        fmt::format("theta_0 has {} entries, the table {} rows", start.theta.size(), rows));
  }
  for (std::size_t r = 0; r < rows; ++r) {
    if (!std::isfinite(start.theta[r])) {
      throw std::invalid_argument(fmt::format("theta_0 entry {} is {}", r, start.theta[r]));
    }
  }
}

void run_sweep_loop(SolveResult& result, const StartView& start, const IterationObserver& observer,
                    const SweepLoop& loop, std::chrono::steady_clock::time_point began) {
  using Clock = std::chrono::steady_clock;
  const SolverOptions& options = result.options;
  // The delta the stop rule amounts to, for observers' progress estimates.
  const double target_delta = stop_delta(options);
  result.iterations = start.iterations;
  result.deltas.assign(start.deltas.begin(), start.deltas.end());
  const bool span = options.certificate == Certificate::span;
  if (span && !loop.change_range) {
    throw std::invalid_argument(fmt::format(
        "certificate = span needs each sweep's signed change range, which this solver of {} does "
        "not give (the distributed solver: use certificate = contraction)",
        to_string(result.variant)));
  }
  result.terminal_rows = loop.terminal_rows;
  if (!span && !start.deltas.empty() && meets_stop_rule(options, start.deltas.back())) {
    result.stop_reason = StopReason::converged;
    return;
  }
  // A finished span solve's start: its theta already holds the shift its range certified.
  if (span && start.span &&
      span_interval(options.gamma, start.span->change_low, start.span->change_high,
                    loop.terminal_rows)
              .half_width <= options.bound) {
    result.span = *start.span;
    result.stop_reason = StopReason::converged;
    return;
  }
  int swept = 0;
  while (result.iterations < options.max_iter) {
    if (loop.stop_requested && loop.stop_requested()) {
      result.stop_reason = StopReason::stopped_by_observer;
      return;
    }
    if (loop.before_sweep) loop.before_sweep(swept);
    const auto sweep_began = Clock::now();
    const std::optional<double> swept_change = loop.sweep();
    if (!swept_change) {  // abandoned on a stop request: the iterate is the last whole sweep's
      result.stop_reason = StopReason::stopped_by_observer;
      return;
    }
    const double change = *swept_change;
    const double took = std::chrono::duration<double>(Clock::now() - sweep_began).count();
    ++result.iterations;
    ++swept;
    if (!std::isfinite(change)) {
      throw NumericalFailure(fmt::format(
          "{} sweep {}: ||theta_k - theta_k-1||_inf is {}, so theta is no longer finite (a "
          "reward or weight that lets it grow without bound?); nothing is reported",
          to_string(result.variant), result.iterations, change));
    }
    result.deltas.push_back(change);
    bool converged = false;
    if (span) {
      std::tie(result.span.change_low, result.span.change_high) = loop.change_range();
      const SpanInterval interval = span_interval(options.gamma, result.span.change_low,
                                                  result.span.change_high, loop.terminal_rows);
      converged = interval.half_width <= options.bound;
      result.span.shift = converged ? interval.shift : 0.0;
    } else {
      converged = meets_stop_rule(options, change);
    }
    if (loop.after_sweep) loop.after_sweep(swept, change, took, converged);
    if (observer) {
      const double seconds = std::chrono::duration<double>(Clock::now() - began).count();
      bool stop =
          observer({result.variant, result.iterations, change, target_delta, options.gamma, seconds,
                    options.max_iter, loop.theta, result.value_order}) == ObserverAction::stop;
      if (loop.agree_stop) stop = loop.agree_stop(stop);
      if (stop && !converged) {
        result.stop_reason = StopReason::stopped_by_observer;
        return;
      }
    }
    if (converged) {
      result.stop_reason = StopReason::converged;
      return;
    }
  }
  result.stop_reason = StopReason::max_iterations;
}

void check_finite_theta(const SolveResult& result, std::span<const double> theta,
                        std::size_t first_state) {
  const std::size_t m = result.actions;
  for (std::size_t r = 0; r < theta.size(); ++r) {
    if (!std::isfinite(theta[r])) {
      throw NumericalFailure(fmt::format(
          "{} after {} sweeps: theta entry ({}, {}) is {}; nothing is reported",
          to_string(result.variant), result.iterations, first_state + r / m, r % m, theta[r]));
    }
  }
}

}  // namespace fuzzyq

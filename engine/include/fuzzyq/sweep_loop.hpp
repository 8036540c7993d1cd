// SPDX-License-Identifier: MIT
#pragma once

// The iteration loop every solver runs: solve() on one process and
// distributed::solve_distributed over MPI. The sweeps' count, their deltas, the stop rules, the
// observers (progress, checkpoints, signals) and the failure checks live here once; a solver
// gives the loop only how to sweep and how to see theta, so that a stop rule, a resume or an
// observer behaves the same on one process and on K ranks.
#include <chrono>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "fuzzyq/solver.hpp"

namespace fuzzyq {

struct SweepLoop {
  // One sweep of theta; returns ||theta_k - theta_k-1||_inf over all of theta (a distributed
  // solver agrees on it across ranks before it returns), or nothing when a stop request abandoned
  // it (theta is then the last whole sweep's). Required.
  std::function<std::optional<double>()> sweep;
  // Optional: asked before each sweep; true ends the loop, stopped, before the sweep begins.
  std::function<bool()> stop_requested;
  // theta now, states x actions row-major, for an observer (a distributed solver: the rank's own
  // rows). Required when there is an observer.
  std::function<std::vector<double>()> theta;
  // Optional, for the planner's trials: before each sweep, and after it with its seconds. `swept`
  // counts this call's sweeps (a resumed solve plans anew).
  std::function<void(int swept)> before_sweep;
  std::function<void(int swept, double change, double seconds, bool converged)> after_sweep;
  // Optional: whether any process asks to stop, given this one's wish. A distributed solver
  // agrees across ranks (a collective call, made after every sweep on every rank when there is an
  // observer, so the observer must be given on every rank or on none); empty: this process's wish.
  std::function<bool(bool)> agree_stop;
  // Required for Certificate::span: the last sweep's smallest and largest theta_k - theta_k-1
  // (signed), and whether the table has terminal rows (the interval is then one-sided).
  std::function<std::pair<double, double>()> change_range;
  bool terminal_rows = false;
};

// Where a solve starts, without copying theta: a SolveStart's fields, or a bare theta_0.
struct StartView {
  std::span<const double> theta;              // empty: theta_0 = 0
  int iterations = 0;                         // sweeps already done
  std::span<const double> deltas;             // their deltas
  std::optional<SpanRecord> span;             // a finished span solve's (SolveStart::span)
  std::span<const std::int32_t> value_order;  // SolveStart::value_order
  StartView() = default;
  StartView(std::span<const double> theta0) : theta(theta0) {}  // NOLINT: a theta_0 is a start
  StartView(const SolveStart& s)
      : theta(s.theta),
        iterations(s.iterations),
        deltas(s.deltas),
        span(s.span),
        value_order(s.value_order) {}
};

// Checks where a solve starts over `rows` theta entries (a distributed solver: the rank's own
// rows): one delta per sweep done, and theta empty (theta_0 = 0, only before any sweep) or of
// `rows` finite entries. std::invalid_argument naming what is wrong.
void check_start(const StartView& start, std::size_t rows);

// Runs the sweeps of `result` (its variant and options set) from `start` until the stop rule,
// options.max_iter or an observer's stop; sets its iterations, deltas and stop_reason (and under
// Certificate::span its change range and the shift the caller then adds to theta when a sweep was
// made). A start whose deltas already meet the contraction stop rule, or whose span record meets
// the span certificate, returns at once, converged; a span solve from any other start sweeps at
// least once, the range of a start's last sweep not being known.
// NumericalFailure when a sweep's change is not finite. `began`: when the solve began (the
// observers' seconds).
void run_sweep_loop(SolveResult& result, const StartView& start, const IterationObserver& observer,
                    const SweepLoop& loop, std::chrono::steady_clock::time_point began);

// NumericalFailure naming the first entry of theta (states x actions, its first row the state
// `first_state`) that is not finite: a NaN leaves the sweeps' maximum change untouched (max(d,
// NaN) is d), so a theta gone NaN could otherwise stop as converged.
void check_finite_theta(const SolveResult& result, std::span<const double> theta,
                        std::size_t first_state = 0);

}  // namespace fuzzyq

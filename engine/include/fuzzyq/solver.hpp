// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/solver_options.hpp"
#include "fuzzyq/sweep_plan.hpp"
#include "fuzzyq/transition_table.hpp"
#include "fuzzyq/variant.hpp"

namespace fuzzyq {

// The blocks block Gauss-Seidel sweeps `states` states in: one per thread asked for
// (options.threads; 0: the calling arena's cores), at most one a state; 0 for the other variants.
// Its result depends on them and on nothing else, so a checkpoint records them and a resume must
// have as many. std::invalid_argument for threads out of range.
[[nodiscard]] std::size_t block_count(Variant variant, const SolverOptions& options,
                                      std::size_t states);

enum class StopReason { converged, max_iterations, stopped_by_observer };

[[nodiscard]] std::string_view to_string(StopReason r) noexcept;

// What an observer sees after each sweep.
struct IterationReport {
  Variant variant;
  int iteration;        // tau, counting from 1
  double delta;         // ||theta_tau - theta_tau-1||_inf
  double target_delta;  // options.delta, or the delta that options.bound amounts to
  double gamma;
  double seconds;      // since the solve started
  int max_iterations;  // options.max_iter: the solve ends at this iteration at the latest
  // The current theta_tau (states x actions, row-major), computed when called: for observers that
  // save checkpoints. Valid only during the call.
  std::function<std::vector<double>()> theta;
  // The visit order of a SerialOrder::value solve (SolveResult::value_order; empty otherwise),
  // which a checkpoint keeps for its resume. Valid only during the call.
  std::span<const std::int32_t> value_order = {};
};

enum class ObserverAction { proceed, stop };

// Called after every sweep on the calling thread; returning stop ends the solve with
// StopReason::stopped_by_observer.
using IterationObserver = std::function<ObserverAction(const IterationReport&)>;

// Asked from outside a solve whether it should stop (a signal, Ctrl-C): must be cheap and
// thread-safe, an atomic flag's load. It is asked before every sweep and during one: every 10 ms
// while a Jacobi or block Gauss-Seidel sweep runs (theta is double-buffered, and the half-written
// copy is dropped), and between slices of about 20 ms of a serial sweep that may take 0.1 s or
// more (which then keeps a copy of its start to put back). Either way the iterate stays the last
// whole sweep's, and the solve returns with StopReason::stopped_by_observer.
using StopRequest = std::function<bool()>;

// What a sweep's change theta_k - theta_k-1 ranged over, signed, and the constant the span
// certificate added to theta_k (its interval's midpoint: Certificate::span).
struct SpanRecord {
  double change_low = 0.0;
  double change_high = 0.0;
  double shift = 0.0;
};

struct SolveResult {
  Variant variant;
  SolverOptions options;      // what it was solved with
  std::vector<double> theta;  // states x actions, row-major
  std::size_t states = 0;
  std::size_t actions = 0;
  int iterations = 0;
  std::vector<double> deltas;  // one per iteration
  StopReason stop_reason = StopReason::max_iterations;
  double seconds = 0.0;  // wall time of the sweeps
  int threads = 1;       // threads the sweeps ran on: at most oneTBB's process-wide cap
  int blocks = 0;        // block Gauss-Seidel's blocks (the threads asked for); 0 for the others
  SweepPlan plan;        // how the sweeps ran, and why (sweep_plan.hpp)
  // Under Certificate::span: the last sweep's change range and the shift added to theta (0 until
  // it met the bound); terminal_rows says whether the table had any (the interval is then
  // one-sided).
  SpanRecord span;
  bool terminal_rows = false;
  // SerialOrder::value's visit order (fuzzyq/value_order.hpp), the start's: the states as the
  // serial and block variants swept them (before block Gauss-Seidel groups them by block). Empty
  // for the other orders and variants. A resume continues in it (SolveStart::value_order).
  std::vector<std::int32_t> value_order;

  [[nodiscard]] bool converged() const noexcept { return stop_reason == StopReason::converged; }
  [[nodiscard]] double final_delta() const noexcept { return deltas.empty() ? 0.0 : deltas.back(); }
  // A posteriori bound on ||theta - theta*||_inf: from the contraction property, gamma * delta /
  // (1 - gamma) for the last delta; under Certificate::span, the span interval's half-width once
  // theta is its midpoint (converged), else the contraction bound, which holds for any theta_k.
  [[nodiscard]] double error_bound() const noexcept {
    if (options.certificate == Certificate::span && converged())
      return span_interval(options.gamma, span.change_low, span.change_high, terminal_rows)
          .half_width;
    return options.gamma * final_delta() / (1.0 - options.gamma);
  }
};

// Where a solve starts: theta_0 = 0 (the paper's start: theta empty), a given theta_0 (a warm
// start), or the state of an earlier solve of the same table and options to continue (a resume:
// the sweeps already done and their deltas). A resumed solve ends bitwise where the uninterrupted
// one would have: each sweep depends only on the theta before it (and, for block Gauss-Seidel, on
// the thread count), and the stop rule only on the deltas.
struct SolveStart {
  std::vector<double> theta;   // states x actions, row-major; empty: all zero
  int iterations = 0;          // sweeps already done
  std::vector<double> deltas;  // their deltas, one per sweep done
  // A finished Certificate::span solve: its last sweep's change range, and the shift already
  // added to theta. With it a resume of the finished solve returns it as it was, bitwise; without
  // it a span solve sweeps once more before it can certify.
  std::optional<SpanRecord> span = std::nullopt;
  // A resumed SerialOrder::value solve's visit order (SolveResult::value_order): the order its
  // first start gave, which the iterate after some sweeps would not give again. Empty: the order
  // comes from theta, which a value-ordered solve after sweeps (iterations > 0) refuses.
  std::vector<std::int32_t> value_order = {};
};

// The start that continues `r` (its theta, iterations and deltas, and its span record when it
// converged under Certificate::span).
[[nodiscard]] SolveStart continue_from(const SolveResult& r);

// Fuzzy Q-iteration over a compiled model in any layout, from theta_0 = 0 (the paper's start) or
// from the given theta_0 (states x actions, row-major: a warm start). Validates the options and
// the size and finiteness of theta_0 first.
[[nodiscard]] SolveResult solve(const CompiledModel& model, Variant variant,
                                const SolverOptions& options,
                                const IterationObserver& observer = {},
                                std::span<const double> theta0 = {});
// The same from a SolveStart (a warm start, or a resume). A start whose deltas already meet the
// stop rule, or whose iterations reach max_iter, returns at once with that stop reason.
[[nodiscard]] SolveResult solve(const CompiledModel& model, Variant variant,
                                const SolverOptions& options, const IterationObserver& observer,
                                const SolveStart& start, const StopRequest& stop = {});
// The same over a bare CSR table. It knows no grid, so the serial variant's MATLAB order is refused
// there (std::invalid_argument): solve a CompiledModel for that.
[[nodiscard]] SolveResult solve(const TransitionTable& table, Variant variant,
                                const SolverOptions& options,
                                const IterationObserver& observer = {},
                                std::span<const double> theta0 = {});

// Several variants of one compiled model, side by side where the threads allow: with T threads
// (options.threads, 0: all cores) and K >= 2 of the variants below to run, each serial variant
// gets one thread and the Jacobi ones share the rest (at least one each), all at once when T >= K.
// The results are those of solving each alone (a Jacobi sweep is bitwise the same on any thread
// count, a serial one runs on one thread), recorded with the threads each ran on. Block
// Gauss-Seidel, whose result depends on its thread count, runs afterwards with all T. theta0 is
// empty or holds one theta_0 (possibly empty) per variant. The observer is called from the thread
// solving each variant, concurrently when they run side by side, so it must be thread-safe.
// Results come back in the order of `variants`.
[[nodiscard]] std::vector<SolveResult> solve_all(
    const CompiledModel& model, const std::vector<Variant>& variants, const SolverOptions& options,
    const IterationObserver& observer = {}, const std::vector<std::vector<double>>& theta0 = {});
// The same with a SolveStart per variant (empty: all from theta_0 = 0).
[[nodiscard]] std::vector<SolveResult> solve_all(const CompiledModel& model,
                                                 const std::vector<Variant>& variants,
                                                 const SolverOptions& options,
                                                 const IterationObserver& observer,
                                                 const std::vector<SolveStart>& starts,
                                                 const StopRequest& stop = {});

// The visiting order of `order` on a grid of this shape: the state and action indices in the order
// the serial variant visits them (both empty for SerialOrder::c, which is index order).
struct SerialVisit {
  std::vector<std::int32_t> states;
  std::vector<std::int32_t> actions;
};
[[nodiscard]] SerialVisit serial_visit(SerialOrder order, const GridShape& shape);

}  // namespace fuzzyq

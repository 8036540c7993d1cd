// SPDX-License-Identifier: MIT
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

#include "fuzzyq/named_values.hpp"

namespace fuzzyq {

// The order in which the serial (Gauss-Seidel) variant visits the rows. Its iteration count
// depends on it; the parallel variant's does not.
enum class SerialOrder {
  c,       // states in the library's row order (last dimension fastest), actions likewise
  matlab,  // states and actions with the first dimension fastest, as the toolbox's fuzzyqi loops
  value,   // states in decreasing value of the solve's start (a warm start), by slices of the
           // grid (fuzzyq/value_order.hpp); actions in index order. Serial and block variants.
};

inline constexpr std::array kSerialOrders = {
    NamedValue<SerialOrder>{SerialOrder::c, "c", "last dimension fastest"},
    NamedValue<SerialOrder>{SerialOrder::matlab, "matlab",
                            "first dimension fastest, as the toolbox; serial only"},
    NamedValue<SerialOrder>{SerialOrder::value, "value",
                            "decreasing value of the start, with a warm start"},
};

[[nodiscard]] std::string_view to_string(SerialOrder order) noexcept;
// A name of kSerialOrders; std::invalid_argument naming the text otherwise.
[[nodiscard]] SerialOrder parse_serial_order(std::string_view text);

// How the Jacobi variants (parallel, parallel-self) sweep a stencil table. Their theta does not
// depend on it: every order computes each row exactly as the reference twins do (sweep_plan.hpp).
// The Gauss-Seidel variants and CSR tables always sweep in row order.
enum class SweepOrder {
  automatic,  // the planner's choice (PlanMode)
  rows,       // the table's own row order, theta row-major
  split9,     // row order, theta in the split9 layout (9 actions, 3 to 8 dimensions, no seam)
  cells,      // rows grouped by the grid cell of their next state (kernels/cell_table.hpp)
};

// How the planner chooses the sweep order when it is automatic (sweep_plan.hpp).
enum class PlanMode {
  automatic,  // measure when the solve is long enough to pay for it, else estimate
  estimate,   // a rule from the table's shape and the kernels' instruction set; nothing timed
  measure,    // time each candidate on the solve's own sweeps, keep the fastest
};

inline constexpr std::array kPlanModes = {
    NamedValue<PlanMode>{PlanMode::automatic, "auto",
                         "time the orders on the solve's own sweeps when it is long enough, else "
                         "estimate"},
    NamedValue<PlanMode>{PlanMode::estimate, "estimate",
                         "a rule from the table's shape and the CPU; nothing timed"},
    NamedValue<PlanMode>{PlanMode::measure, "measure", "always time them"},
};

[[nodiscard]] std::string_view to_string(PlanMode mode) noexcept;
// A name of kPlanModes; std::invalid_argument naming the text otherwise.
[[nodiscard]] PlanMode parse_plan_mode(std::string_view text);

inline constexpr std::array kSweepOrders = {
    NamedValue<SweepOrder>{SweepOrder::automatic, "auto", "the planner's choice"},
    NamedValue<SweepOrder>{SweepOrder::rows, "rows", "row order"},
    NamedValue<SweepOrder>{SweepOrder::split9, "split9", "row order, theta split for 9 actions"},
    NamedValue<SweepOrder>{SweepOrder::cells, "cells",
                           "rows grouped by the cell of the next state"},
};

[[nodiscard]] std::string_view to_string(SweepOrder order) noexcept;
// A name of kSweepOrders; std::invalid_argument naming the text otherwise.
[[nodiscard]] SweepOrder parse_sweep_order(std::string_view text);

// What certifies the error of a solve stopped on `bound` (SolverOptions::bound > 0), from the
// last sweep's change d = theta_k - theta_k-1:
enum class Certificate {
  // The contraction bound gamma ||d||_inf / (1 - gamma) on ||theta_k - theta*||_inf: any variant.
  contraction,
  // McQueen and Porteus's span bound: theta* lies in [theta_k + f min d, theta_k + f max d],
  // f = gamma / (1 - gamma), so the midpoint theta_k + f (min d + max d) / 2, which the solve then
  // returns (a constant shift: the same greedy policy), is within f (max d - min d) / 2. It needs
  // a mapping that commutes with adding a constant: the parallel variant (Jacobi, the paper's
  // rule). Rows whose next state is terminal take no shift, and there the interval is the
  // one-sided [theta_k + f min(min d, 0), theta_k + f max(max d, 0)].
  span,
};
inline constexpr std::array kCertificates = {
    NamedValue<Certificate>{Certificate::contraction, "contraction",
                            "gamma delta / (1 - gamma), any variant"},
    NamedValue<Certificate>{Certificate::span, "span",
                            "McQueen-Porteus: the parallel variant; theta is returned shifted to "
                            "the interval's midpoint; far fewer sweeps when gamma is near 1"},
};

[[nodiscard]] std::string_view to_string(Certificate certificate) noexcept;
// A name of kCertificates; std::invalid_argument naming the text otherwise.
[[nodiscard]] Certificate parse_certificate(std::string_view text);

// The span certificate's interval for a sweep whose changes lie in [low, high]: its midpoint's
// offset from theta_k and its half-width, the certified error of the midpoint.
struct SpanInterval {
  double shift = 0.0;
  double half_width = 0.0;
};
[[nodiscard]] SpanInterval span_interval(double gamma, double low, double high,
                                         bool terminal_rows) noexcept;

// The most threads any call takes: oneTBB fails inside its allocator for arenas of tens of
// thousands of threads (65,537 crashed), and no process of this library has more cores than this.
inline constexpr int kMaxThreads = 1024;

// The settings of a solve, as a plain record (the HiGHS habit): the same names serve the command
// line, problem files and results.json. Defaults are the paper's (section 6.1).
struct SolverOptions {
  double gamma = 0.98;  // discount factor, in [0, 1)
  double delta = 0.01;  // stop when ||theta_tau - theta_tau-1||_inf <= delta; > 0
  int max_iter = 1000;  // stop after this many sweeps at the latest; >= 1
  int threads = 0;      // oneTBB threads for the parallel variant; 0: all cores
  SerialOrder serial_order = SerialOrder::c;
  // > 0: stop instead when the certified error, the a-posteriori bound gamma delta / (1 - gamma)
  // on ||theta - theta*||_inf, is at most this (delta is then not used). 0: off.
  double bound = 0.0;
  Certificate certificate = Certificate::contraction;
  // A solve's result records the order it used (rows, split9 or cells), never automatic, so that
  // passing its options again replays its plan.
  SweepOrder sweep_order = SweepOrder::automatic;
  PlanMode plan = PlanMode::automatic;
  // Refuse (ResourceError, before anything is allocated) a table whose one sweep is more than
  // this many corner x action terms (rows x corners per row x actions): 10^11 is tens of seconds
  // per sweep on 2 cores, and hours for a solve; a problem of 100,000 actions is 10^12. 0: no
  // limit. Not recorded with a solution: it changes no result.
  double max_sweep_terms = 1e11;
};

// The corner x action terms of one sweep over a table of `rows` rows of `corners` entries each
// (at most) and `actions` actions; ResourceError naming them, their product and the limit when it
// is above options.max_sweep_terms.
void check_sweep_terms(std::size_t rows, std::size_t corners, std::size_t actions,
                       const SolverOptions& options);

// Throws std::invalid_argument naming the option and its value when one is out of range.
void validate(const SolverOptions& options);

// The stop rule: whether a sweep that changed theta by `delta` (the infinity norm) ends the solve.
// With options.bound > 0, when the certified error gamma delta / (1 - gamma) is at most the bound;
// else when delta <= options.delta.
[[nodiscard]] bool meets_stop_rule(const SolverOptions& options, double delta) noexcept;
// The delta the stop rule amounts to (for progress estimates).
[[nodiscard]] double stop_delta(const SolverOptions& options) noexcept;

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

// What one variant's solve over one table sweeps with, decided before its first sweep: the
// checks of the options against the variant and the table, the row rule, the visit order, the
// threads and blocks, and the sweep plan's first body with the record of why (fuzzyq/
// sweep_plan.hpp). solve_table (solver.cpp) only executes it; the timed trials that may change
// the body later are sweep_planner.hpp's.

#include <fmt/format.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "fuzzyq/kernels/cell_table.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"
#include "fuzzyq/log.hpp"
#include "fuzzyq/plan_wisdom.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/stencil_table.hpp"
#include "fuzzyq/sweep_loop.hpp"
#include "fuzzyq/value_order.hpp"
#include "sweep_planner.hpp"
#include "thread_arena.hpp"

namespace fuzzyq::detail {

struct SweepSetup {
  bool serial = false;  // Gauss-Seidel on one thread, in place
  bool block = false;   // block Gauss-Seidel
  bool jacobi = false;  // the parallel variants
  bool by_value = false;
  kernels::RowRule rule = kernels::RowRule::paper;
  SerialVisit visit;  // the serial and block variants' visit order; empty: index order
  int threads = 1;    // the threads that run (at most oneTBB's cap)
  std::size_t blocks =
      0;  // block Gauss-Seidel's blocks: the threads asked for, at most one a state
  std::vector<std::int32_t> block_order;  // the value order grouped by block
  // Whether the sweep plan has bodies to choose from (a Jacobi variant over a stencil table or a
  // stochastic table of stencil sub-rows), and its first.
  bool choice = false;
  bool split9_fits = false;
  Body body = kRows;
  bool may_measure = false;  // the estimate's choice, which the solve's own sweeps may time
  std::string wisdom_key;    // where a measured plan is kept (empty: nothing to keep)
  SweepPlan plan;
};

// 2^d x M for a stencil table: the multiply-adds of one row, a stochastic table's of one sub-row
// (0 for CSR, which has one body).
template <class View>
std::size_t view_terms(const View& view, std::size_t actions) {
  if constexpr (std::is_same_v<View, kernels::StencilView>) {
    return (std::size_t{1} << view.dims) * actions;
  } else if constexpr (std::is_same_v<View, kernels::ExpectedStencilView>) {
    return view_terms(view.sub, actions);
  } else {
    return 0;
  }
}

// The most entries (corners) a row of the table has; a stochastic row's are its sub-rows'.
inline std::size_t table_corners(const StencilTable& t) { return std::size_t{1} << t.dims(); }
inline std::size_t table_corners(const StochasticTable& t) { return t.samples() << t.dims(); }
template <class Table>
std::size_t table_corners(const Table& t) {
  std::size_t most = 0;
  const auto& ptr = t.row_ptr();
  for (std::size_t r = 0; r + 1 < ptr.size(); ++r)
    most = std::max<std::size_t>(most, static_cast<std::size_t>(ptr[r + 1] - ptr[r]));
  return most;
}

// Index order of a grid with the first dimension fastest, as C indices (last dimension fastest).
std::vector<std::int32_t> first_fastest(const std::vector<std::size_t>& counts);

// The visit order of the serial and block variants: the value order of the start (or the one a
// resume carries), the toolbox's, or the index order (empty).
template <class Table>
SerialVisit visit_of(const Table& table, Variant variant, const SolverOptions& options,
                     const GridShape* shape, const StartView& start, bool by_value) {
  SerialVisit visit;
  if (by_value) {
    if (start.theta.empty()) {
      logger()->warn(
          "serial_order = value orders the states by the solve's start, and this one starts from "
          "theta_0 = 0: every state ties, and the order is the index order (give a warm start)");
    }
    visit.states =
        !start.value_order.empty()
            ? std::vector<std::int32_t>(start.value_order.begin(), start.value_order.end())
            : value_order(start.theta, table.states(), table.actions(),
                          value_slices(shape, table.states()));
  } else if (is_serial(variant) && options.serial_order != SerialOrder::c) {
    if (shape == nullptr) {
      throw std::invalid_argument(
          "the serial variant's MATLAB order needs the grid's shape: solve a CompiledModel");
    }
    visit = serial_visit(options.serial_order, *shape);
  }
  return visit;
}

// Refuses what the variant, the options and the table do not allow together, naming why.
template <class Table>
void check_sweep_request(const Table& table, Variant variant, const SolverOptions& options,
                         const StartView& start, bool by_value) {
  constexpr bool kStencil = std::is_same_v<Table, StencilTable>;
  if (is_block(variant) && options.serial_order == SerialOrder::matlab) {
    throw std::invalid_argument(
        "block Gauss-Seidel sweeps its blocks in row order (c) or value order, not matlab");
  }
  if (by_value && start.iterations > 0 && start.value_order.empty()) {
    // The order is the start's (a warm start's); a checkpoint's theta would give another one.
    throw std::invalid_argument(fmt::format(
        "serial_order = value orders the states by the solve's start, which a resume after {} "
        "sweeps no longer has, and this one does not carry its order (SolveStart::value_order; a "
        "checkpoint keeps it): start the solve again from its warm start",
        start.iterations));
  }
  if (!start.value_order.empty()) {
    if (!by_value) {
      throw std::invalid_argument(fmt::format(
          "a start with a value order is a serial_order = value solve's; this one is {} in the "
          "{} order",
          to_string(variant), to_string(options.serial_order)));
    }
    check_visit_order(start.value_order, table.states());
  }
  if (options.certificate == Certificate::span && variant != Variant::parallel) {
    throw std::invalid_argument(fmt::format(
        "certificate = span holds for the parallel variant only (Jacobi with the paper's rule, "
        "which commutes with adding a constant), not for {}: use certificate = contraction",
        to_string(variant)));
  }
  const bool jacobi = sweep_of(variant) == Sweep::jacobi;
  if constexpr (std::is_same_v<Table, StochasticTable>) {
    if (rule_of(variant) == kernels::RowRule::self) {
      throw std::invalid_argument(fmt::format(
          "{} is not defined for a stochastic model: the self rule solves a row's own term in "
          "closed form, which the maximum inside the expectation over the {} disturbance nodes "
          "does not allow; use parallel, serial or block-gs",
          to_string(variant), table.samples()));
    }
    if (options.sweep_order == SweepOrder::split9 && jacobi &&
        kernels::preferred_theta_layout(table.view().sub, table.actions()) !=
            kernels::ThetaLayout::split9) {
      throw std::invalid_argument(
          "sweep order split9 needs 9 actions, 3 to 8 dimensions, a last stride of 1 and no row "
          "across a periodic seam");
    }
  }
  // The Gauss-Seidel variants keep their row order whatever is asked (their counts depend on it).
  if ((options.sweep_order == SweepOrder::cells || options.sweep_order == SweepOrder::split9) &&
      jacobi && !kStencil && !std::is_same_v<Table, StochasticTable>) {
    throw std::invalid_argument(fmt::format(
        "sweep order {} needs the stencil layout; this table is CSR (compile with --layout "
        "stencil or auto)",
        to_string(options.sweep_order)));
  }
  if constexpr (kStencil) {
    const auto view = table.view();
    if (options.sweep_order == SweepOrder::split9 && jacobi &&
        kernels::preferred_theta_layout(view, table.actions()) != kernels::ThetaLayout::split9) {
      throw std::invalid_argument(
          kernels::split9_fits(view, table.actions())
              ? std::string("sweep order split9: ") + kernels::kNoSplit9
              : std::string("sweep order split9 needs 9 actions, 3 to 8 dimensions, a last stride "
                            "of 1 and no row across a periodic seam"));
    }
  }
}

// The sweep plan's first body, and why (fuzzyq/sweep_plan.hpp): the option's, a kept
// measurement's, or the estimate's (which the solve's own sweeps may then time).
template <class Table>
void choose_first_body(const Table& table, const SolverOptions& options, SweepSetup& s) {
  SweepPlan& plan = s.plan;
  const auto view = table.view();
  const std::size_t m = table.actions();
  if (!s.choice) {
    plan.body = s.serial  ? "gauss-seidel"
                : s.block ? "block-gauss-seidel"
                          : std::string(body_name(s.body));
    plan.decided_by = "only";
    plan.why = std::is_same_v<Table, StencilTable> || std::is_same_v<Table, StochasticTable>
                   ? "one body for this variant"
                   : "one body for a CSR table";
    return;
  }
  if (options.sweep_order != SweepOrder::automatic) {
    s.body = options.sweep_order;
    plan.decided_by = "option";
    plan.why = fmt::format("sweep_order = {}", to_string(options.sweep_order));
    return;
  }
  const auto known = options.plan == PlanMode::automatic ? recall_plan(s.wisdom_key) : std::nullopt;
  const auto kept = known ? value_named(kSweepOrders, known->body) : std::nullopt;
  if (kept && *kept != SweepOrder::automatic && (*kept != kSplit9 || s.split9_fits) &&
      (*kept != kCells || may_sweep_cells(options.sweep_order, options.plan, options.max_iter))) {
    s.body = *kept;
    plan.decided_by = "wisdom";
    plan.why = "measured before on this CPU for a table of this shape (fuzzyq/plan_wisdom.hpp)";
    plan.measured = known->measured;
    return;
  }
  const bool wide = kernels::cell_sweep_is_wide();
  s.body = estimated_body(view_terms(view, 1), m, wide, s.split9_fits, options.max_iter);
  plan.decided_by = "estimate";
  plan.why = fmt::format("{} corner x action terms per row, cell sweep {}{}", view_terms(view, m),
                         wide ? "with AVX-512" : "without AVX-512",
                         options.max_iter < kCellsFromMaxIter
                             ? fmt::format(", at most {} sweeps (the cells pay from {})",
                                           options.max_iter, kCellsFromMaxIter)
                             : std::string());
  s.may_measure = options.plan != PlanMode::estimate;
}

// What a measured plan is kept under (fuzzyq/plan_wisdom.hpp): the CPU, the kernels' copy, the
// stencil's shape, the rows to the power of two (where the table leaves the caches), the rule and
// the threads. Empty for a CSR table, which has one body.
template <class View>
std::string wisdom_key(const std::string& cpu_target, const View& view, std::size_t actions,
                       kernels::RowRule rule, int threads) {
  if constexpr (std::is_same_v<View, kernels::ExpectedStencilView>) {
    // The expectation's passes make a stochastic table's bodies compare otherwise.
    return wisdom_key(cpu_target, view.sub, actions, rule, threads) +
           fmt::format(", {} disturbance nodes", view.samples());
  } else if constexpr (!std::is_same_v<View, kernels::StencilView>) {
    return {};
  } else {
    std::size_t rows_log2 = 0;
    while ((std::size_t{2} << rows_log2) <= view.rows()) ++rows_log2;
    return fmt::format(
        "{} | {} | stencil, {} dimensions, {} actions, {} terms per row, 2^{} rows, {} rule, {} "
        "threads",
        cpu_model_name(), cpu_target, view.dims, actions, view_terms(view, actions), rows_log2,
        rule == kernels::RowRule::self ? "self" : "paper", threads);
  }
}

// Everything above, for one variant over one table.
template <class Table>
SweepSetup setup_sweeps(const Table& table, Variant variant, const SolverOptions& options,
                        const GridShape* shape, const StartView& start) {
  SweepSetup s;
  s.serial = is_serial(variant);
  s.block = is_block(variant);
  s.jacobi = !s.serial && !s.block;
  s.rule = rule_of(variant);
  s.by_value = (s.serial || s.block) && options.serial_order == SerialOrder::value;
  check_sweep_request(table, variant, options, start, s.by_value);
  s.visit = visit_of(table, variant, options, shape, start, s.by_value);
  // The threads that run; block Gauss-Seidel's blocks are the threads asked for (block_count), so
  // that its result does not depend on the machine's cores.
  s.threads = s.serial ? 1 : threads_that_run(options.threads);
  s.blocks = block_count(variant, options, table.states());
  if (s.block && s.by_value) s.block_order = order_within_blocks(s.visit.states, s.blocks);
  // A stochastic table's Jacobi sweep is each node's deterministic sweep, so it has the stencil's
  // bodies, planned alike (the Gauss-Seidel sweeps take row-major theta).
  constexpr bool kStencil = std::is_same_v<Table, StencilTable>;
  constexpr bool kStochastic = std::is_same_v<Table, StochasticTable>;
  s.choice = (kStencil || kStochastic) && s.jacobi;
  if constexpr (kStencil) {
    s.split9_fits = kernels::preferred_theta_layout(table.view(), table.actions()) ==
                    kernels::ThetaLayout::split9;
  }
  if constexpr (kStochastic) {
    s.split9_fits = kernels::preferred_theta_layout(table.view().sub, table.actions()) ==
                    kernels::ThetaLayout::split9;
  }
  s.plan.cpu_target = kernels_cpu_target();
  s.wisdom_key = wisdom_key(s.plan.cpu_target, table.view(), table.actions(), s.rule, s.threads);
  choose_first_body(table, options, s);
  return s;
}

}  // namespace fuzzyq::detail

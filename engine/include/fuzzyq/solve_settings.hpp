// SPDX-License-Identifier: MIT
#pragma once

// What a caller names for a solve, as `fuzzyq solve`'s flags and Python's keywords give it (the
// table of solve options names each once): the one record both front ends parse into, and the
// two steps that turn it into a solve: the options (the problem's with the named ones on top) and
// the plan (made afresh, or a recorded one replayed). Unset is the problem's own setting, or the
// planner's choice; a refusal names the option as the front end spells it.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solve_option_table.hpp"
#include "fuzzyq/solve_plan.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq {

struct SolveSettings {
  std::vector<Variant> variants;  // named (--variant, variant=, the problem file's); empty: none
  std::optional<double> gamma, delta, bound, max_sweep_terms;
  std::optional<int> max_iter;
  int threads = 0;  // 0: all cores
  std::optional<std::string> certificate, serial_order;
  std::string sweep_order = "auto";
  std::string plan = "auto";  // the sweep planner's mode: auto, estimate or measure
  // A recorded solve plan (results.json's solve_plan, JSON text) to run again instead of
  // planning, and where it came from (for messages); empty: plan afresh.
  std::string replay, replay_where;
  std::vector<std::size_t> warm_grid;  // a coarser grid to solve first; empty: none named
  std::optional<std::string> warm_variant;
  // A start given beside these (theta0, a saved solution, a checkpoint), which the planner
  // routes around and a replayed plan's warm grid gives way to.
  SolveRequest::Start start = SolveRequest::Start::none;
  bool distributed = false;  // under mpirun (fuzzyq/solve_plan.hpp)
  FrontEnd front = FrontEnd::command_line;
};

// The problem's solver options with the settings on top, validated. std::invalid_argument naming
// the option and value as s.front spells it.
[[nodiscard]] SolverOptions solver_options(const SolverOptions& problem_options,
                                           const SolveSettings& s);

// The solve's plan from the settings and `options` (solver_options'): s.replay's route, refusing
// a variant, certificate, serial order or warm grid named beside it, its warm grid dropped when a
// start is given; else plan_solve's for what the settings name (a warm grid checked against the
// problem). std::invalid_argument naming the option, InputError naming s.replay_where.
[[nodiscard]] SolvePlan plan_of(const Problem& problem, const SolverOptions& options,
                                const SolveSettings& s);

}  // namespace fuzzyq

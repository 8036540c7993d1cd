// SPDX-License-Identifier: MIT
#pragma once

// The solve plan: which route a solve takes to its goal, decided once, before anything is
// compiled, and read by everything after (the command line, Python, results.json). A route is the
// variants to run, the certificate that stops them, the serial order, and the warm start from a
// coarser grid with the variant that solves it. What the caller names is honoured; what the caller
// leaves open is the planner's:
//  - a goal of a certified error (SolverOptions::bound > 0) with no variant named takes the
//    fastest route the planner knows for the table's size (plan_solve's rule, docs/DESIGN.md);
//  - a stop on delta, or named variants, runs as named: the paper's two variants when none is
//    named, the contraction certificate unless span is named, no warm start unless one is named.
// The sweep body each variant then runs is the sweep planner's (fuzzyq/sweep_plan.hpp), made per
// variant when its sweeps start. The plan is a function of the problem's shape, the options and the
// request alone, never of a clock: the same command plans the same route on any machine, and so
// gives the same bits for the same threads.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq {

// What the caller named; whatever is unset is the planner's to choose.
struct SolveRequest {
  std::vector<Variant> variants;            // empty: none named
  std::optional<Certificate> certificate;   // unset: none named
  std::optional<SerialOrder> serial_order;  // unset: none named (the problem's own is a default)
  std::vector<std::size_t> warm_grid;       // a coarser grid named to start from; empty: none
  std::optional<Variant> warm_variant;      // the variant named to solve warm_grid
  // The start given, if any: a theta_0 (a saved solution to start from, Python's theta0), from
  // which a goal route sweeps in its value order, or a checkpoint to resume, whose route is planned
  // as the solve it continues was (its start is in the checkpoint). Either way the planner adds no
  // warm start from a coarser grid.
  enum class Start { none, theta, checkpoint };
  Start start = Start::none;
  // Under mpirun: the distributed solver runs one process's variants as block Gauss-Seidel over
  // the ranks and has no span certificate or value order, so a goal is solved as named.
  bool distributed = false;
};

// One choice the plan made and why, for results.json and the log.
struct PlanChoice {
  std::string what;   // "variants", "certificate", "serial_order", "warm_grid"
  std::string value;  // as the command line writes it
  std::string why;
};

struct SolvePlan {
  std::vector<Variant> variants;
  // The fine solves' options: the caller's with the certificate and the serial order decided.
  SolverOptions options;
  std::vector<std::size_t> warm_grid;   // solve this coarser grid first; empty: no warm start
  std::optional<Variant> warm_variant;  // its variant; unset: each fine variant's own
  // "goal" (the planner chose the route for the bound) or "request" (as named).
  std::string decided_by;
  std::string route;  // the route in a few words
  std::vector<PlanChoice> choices;
};

// A goal route starts from a coarser grid (coarse_grid) when that grid has at most 1/8 of the
// problem's rows (states x actions): with fewer dimensions, or dimensions of 3 centers or fewer,
// the coarse solve costs about as much as it saves (docs/DESIGN.md, the solve plan;
// bench/route_bench.py measures both sides).
inline constexpr std::size_t kWarmGridRowsRatio = 8;

// The plan for solving `problem` with `options` (the problem's settings with the caller's on
// top), given what the caller named. std::invalid_argument naming the conflict when the request
// contradicts itself (a span certificate named with a variant other than parallel).
[[nodiscard]] SolvePlan plan_solve(const Problem& problem, const SolverOptions& options,
                                   const SolveRequest& request);

// The coarser grid a goal route starts from: about half the centers of each dimension of n. An odd
// n gives the odd one of (n - 1) / 2 and (n + 1) / 2, which keeps a center at the dimension's
// middle, where a control problem's goal usually lies (the origin of a symmetric domain): on the
// 31 x 31 x 15 x 15 navigation grid a start from 15 x 15 x 7 x 7 takes block-gs-self 26 sweeps to
// the bound 0.49, one from 16 x 16 x 8 x 8 (no middle center) 70, the same as from zero. An even
// n gives n / 2; n <= 3 stays.
[[nodiscard]] std::size_t coarse_count(std::size_t n);
[[nodiscard]] std::vector<std::size_t> coarse_grid(const Problem& problem);

// A recorded plan (to_json_text's text, results.json's "solve_plan"), run again: the same route,
// and so the same bits for the same problem, options and threads. `options` are the solve's (the
// problem's with the caller's on top); the certificate and serial order are the record's.
// decided_by becomes "replay", the record's route and choices are kept. InputError naming `where`,
// the key and the value when the record is not a plan, or does not fit the problem (a warm grid of
// another dimension count, or finer than the problem).
[[nodiscard]] SolvePlan replay_plan(std::string_view json_text, const Problem& problem,
                                    const SolverOptions& options, std::string_view where);

// The plan as JSON text (results.json's "solve_plan"): decided_by, route, variants, certificate,
// serial_order, warm_grid, warm_variant and each choice with its reason.
[[nodiscard]] std::string to_json_text(const SolvePlan& plan);

}  // namespace fuzzyq

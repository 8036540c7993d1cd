// SPDX-License-Identifier: MIT
#pragma once

// Where each variant of a solve job starts, when not from a checkpoint: theta_0 = 0, the theta_0
// given, a saved solution of the same model (any grid) interpolated onto the problem's centers,
// or the plan's coarser grid solved first and interpolated. One process's job (run_solve_job) and
// each rank of a distributed one (its own states) start the same way.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solve_option_table.hpp"
#include "fuzzyq/solve_plan.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq {

// Where a variant started when not from zero, and what getting there cost: results.json's
// warm_start record and Python's Result.warm_start.
struct WarmStartRecord {
  std::vector<std::size_t> grid;     // the coarser grid solved first; empty for a saved solution
  std::filesystem::path solution;    // the saved solution started from; empty for a coarser grid
  std::string variant, certificate;  // what solved it (a saved solution's certificate: empty)
  std::size_t rows = 0;
  int iterations = 0;
  double solve_seconds = 0.0;  // the coarse grid's sweeps
  // Everything the start cost: the coarse compile and sweeps or the solution's reading, and the
  // interpolation onto the problem's centers (the solve's own seconds hold none of it).
  double seconds = 0.0;
};

// The record as results.json writes it (JSON text of an object).
[[nodiscard]] std::string to_json_text(const WarmStartRecord& record);

// What a job is given to start from beside the plan's warm grid: at most one of them.
struct GivenStart {
  std::vector<double> theta0;        // theta_0 (states x actions)
  std::filesystem::path warm_start;  // a saved solution of the same model, on any grid
  std::filesystem::path resume;      // a checkpoint to continue (read by the job's runner)
};

struct JobStarts {
  std::vector<SolveStart> starts;                       // one per variant
  std::vector<std::optional<WarmStartRecord>> records;  // the same; unset: from zero or theta0
};

// std::invalid_argument naming two of the starts the job gives (theta0, warm_start, resume, and
// the plan's warm grid) when it gives more than one, or theta0 when its size is not the problem's.
void check_starts(const Problem& problem, const SolvePlan& plan, const GivenStart& given,
                  FrontEnd front);

// The starts of `variants` on the problem's states [first, first + count) (their theta_0 rows
// only, count x actions each). The plan's coarser grid is solved by plan.warm_variant, once for
// all, or by each of `variants` (the variants the solve runs as: under mpirun the ranks' block
// Gauss-Seidel), with the plan's options, a block variant with `coarse_blocks` blocks (so that a
// distributed solve's coarse grid is the same on every rank). InputError naming the solution
// when the warm start is not one of this model; std::invalid_argument naming the options when
// check_starts refuses (resume among the starts: the caller reads the checkpoint), naming
// the option when the coarse grid does not fit the problem.
// The coarse grid is compiled with `compile` and stopped by `stop`; messages name the options as
// `front` spells them.
[[nodiscard]] JobStarts job_starts(const Problem& problem, const SolvePlan& plan,
                                   const GivenStart& given, const CompileOptions& compile,
                                   const StopRequest& stop, FrontEnd front,
                                   const std::vector<Variant>& variants, int coarse_blocks,
                                   std::size_t first, std::size_t count);

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

// Where each variant of a solve job starts, when not from a checkpoint: theta_0 = 0, the theta_0
// given, a saved solution of the same model (any grid) interpolated onto the problem's centers,
// or the plan's coarser grid solved first and interpolated. One process's job (run_solve_job) and
// each rank of a distributed one (its own states) start the same way.

#include <cstddef>
#include <optional>
#include <vector>

#include "fuzzyq/solve_job.hpp"

namespace fuzzyq {

struct JobStarts {
  std::vector<SolveStart> starts;                       // one per variant
  std::vector<std::optional<WarmStartRecord>> records;  // the same; unset: from zero or theta0
};

// std::invalid_argument naming two of the starts the job gives (theta0, warm_start, resume, and
// the plan's warm grid) when it gives more than one, or theta0 when its size is not the problem's.
void check_starts(const Problem& problem, const SolveJob& job);

// The starts of `variants` on the problem's states [first, first + count) (their theta_0 rows
// only, count x actions each). The plan's coarser grid is solved by plan.warm_variant, once for
// all, or by each of `variants` (the variants the solve runs as: under mpirun the ranks' block
// Gauss-Seidel), with the plan's options, a block variant with `coarse_blocks` blocks (so that a
// distributed solve's coarse grid is the same on every rank). InputError naming the solution
// when job.warm_start is not one of this model; std::invalid_argument naming the options when
// check_starts refuses (job.resume among the starts: the caller reads the checkpoint), naming
// the option when the coarse grid does not fit the problem.
[[nodiscard]] JobStarts job_starts(const Problem& problem, const SolveJob& job,
                                   const std::vector<Variant>& variants, int coarse_blocks,
                                   std::size_t first, std::size_t count);

}  // namespace fuzzyq

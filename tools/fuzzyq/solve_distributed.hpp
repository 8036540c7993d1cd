// SPDX-License-Identifier: MIT
#pragma once

// `mpirun -np K fuzzyq solve ...`: the same command line, solved by fuzzyq::distributed on K
// ranks (docs/DISTRIBUTED.md). Only in an MPI build (FUZZYQ_WITH_MPI).
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/distributed.hpp"
#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq::cli {

// MPI for the process's lifetime when it was started by mpirun (Open MPI's, PMIx's or MPICH's
// environment says so); nothing otherwise, so that a plain `fuzzyq` never touches MPI.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  [[nodiscard]] static bool active() noexcept;
  [[nodiscard]] static int rank() noexcept;   // 0 when not active
  [[nodiscard]] static int ranks() noexcept;  // 1 when not active
};

// Runs work() on every rank; the lowest failing rank's error is thrown on all of them.
void on_every_rank(const std::function<void()>& work);

struct DistributedSolve {
  std::vector<SolveResult> results;  // without theta: each rank holds its own rows only
  std::vector<distributed::DistributedResult> solved;
  nlohmann::json record;  // on rank 0, per variant and rank: what each held, sent and spent
};
// How the variants start and what is kept on the way.
struct DistributedRun {
  // Per variant (empty: all from theta_0 = 0): where it starts, its theta this rank's own rows.
  std::vector<SolveStart> starts;
  std::filesystem::path checkpoint;  // empty: no checkpoints (a signal still stops the solve)
  double checkpoint_every = 60.0;    // seconds between checkpoints, on rank 0's clock
  IterationObserver progress;        // called on rank 0 only (the progress line)
};

// The variants one after another on every rank. A checkpoint (fuzzyq/checkpoint_files.hpp's
// format, each rank its own rows) is written every checkpoint_every seconds, after the last
// sweep, and when a signal on any rank stops the solve; the stop then throws Interrupted, on
// every rank, saying how to resume. A variant records under the name it runs as
// (distributed::variant_on), with its blocks as its threads.
[[nodiscard]] DistributedSolve solve_distributed(const Problem& problem,
                                                 const std::vector<Variant>& variants,
                                                 const SolverOptions& options,
                                                 const distributed::DistributedOptions& how,
                                                 const DistributedRun& run);

// The checkpoint `dir` read on every rank, each its own rows (collective).
[[nodiscard]] std::vector<CheckpointEntry> read_distributed_checkpoint(
    const std::filesystem::path& dir, const Problem& problem, const SolverOptions& options);

// Writes the solution as one artifact, each rank its own theta rows (collective).
void save_distributed(const std::filesystem::path& dir, const Problem& problem,
                      const DistributedSolve& solve, const std::string& problem_file,
                      std::string_view extra_json);

}  // namespace fuzzyq::cli

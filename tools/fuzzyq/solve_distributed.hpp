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
[[nodiscard]] DistributedSolve solve_distributed(const Problem& problem,
                                                 const std::vector<Variant>& variants,
                                                 const SolverOptions& options,
                                                 std::optional<Layout> layout, int threads);

// Writes the solution as one artifact, each rank its own theta rows (collective).
void save_distributed(const std::filesystem::path& dir, const Problem& problem,
                      const DistributedSolve& solve, const std::string& problem_file,
                      std::string_view extra_json);

}  // namespace fuzzyq::cli

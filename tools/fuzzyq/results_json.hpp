// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq::cli {

// The problem as results.json describes it: names, centers of each dimension, the action list, and
// the row/column order of theta.
[[nodiscard]] nlohmann::json problem_json(const Problem& problem);

// One variant's outcome: iterations, deltas, stop reason, bound, seconds, threads.
[[nodiscard]] nlohmann::json solve_json(const SolveResult& result, const SolverOptions& options);

// Pretty-printed, written atomically.
void write_json(const std::filesystem::path& path, const nlohmann::json& doc);

}  // namespace fuzzyq::cli

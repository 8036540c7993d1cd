// SPDX-License-Identifier: MIT
#pragma once

// What `fuzzyq study consistency` and `fuzzyq study refine` share: the flags of their solves and
// outputs, the reference's memory check, and the atomic write of their JSON and CSV.
#include <CLI/CLI.hpp>

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "fuzzyq/partition.hpp"
#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq::cli {

struct StudyArgs {
  std::size_t eval_points = 101;
  double bound = 0.0;  // 0: the study's default, 1e-6 of max_abs_reward / (1 - gamma)
  std::string variant = "serial";
  int threads = 0;
  std::filesystem::path out{};
  std::filesystem::path csv{};
  std::string max_memory{};
};

// --eval-points, --bound, --variant, --threads, --out, --csv and --max-memory.
void add_study_args(CLI::App& cmd, StudyArgs& args);

// --out and --csv checked writable before any work; --variant parsed (UsageError naming it).
[[nodiscard]] Variant check_study_args(const StudyArgs& args);

// A study's largest parts, refused for memory (check_memory, --max-memory) before anything starts:
// the reference on `reference` centres per dimension (its thetas checked by arithmetic before its
// partition is built), the Q values at the evaluation points, and the outcomes of `starts` starts
// per dimension (0: none).
void check_study_memory(const Problem& problem, std::size_t reference, std::size_t eval_points,
                        std::size_t starts, Variant variant, const SolverOptions& options,
                        const std::string& max_memory);

// The JSON document to --out and the CSV text to --csv (when given), both or neither.
void write_study_outputs(const StudyArgs& args, const nlohmann::json& doc, const std::string& csv);

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fuzzyq/policy.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/solution_files.hpp"
#include "problem_args.hpp"

namespace fuzzyq::cli {

// Where a command gets its solved theta: a saved solution (--solution DIR, whose results.json
// records the problem) or a bare .npy file (--theta FILE with --problem or --problem-file).
struct PolicySourceArgs {
  ProblemChoice choice;
  std::filesystem::path theta;
  std::filesystem::path solution;
  std::string variant;  // of the solution; empty: serial when present
};

void add_policy_source_options(CLI::App& cmd, PolicySourceArgs& args);

struct PolicySource {
  ProblemDefinition definition;
  std::vector<double> theta;
  std::optional<Solution> solution;  // for --solution
};

// Exactly one of --solution and --theta; UsageError otherwise or when the source is unusable.
[[nodiscard]] PolicySource load_policy_source(const PolicySourceArgs& args);

// "crisp" or "interpolated" (UsageError naming --policy otherwise). The policy refers to `problem`.
[[nodiscard]] std::unique_ptr<Policy> make_policy(const std::string& kind, const Problem& problem,
                                                  const std::vector<double>& theta);

}  // namespace fuzzyq::cli

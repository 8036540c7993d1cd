// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fuzzyq/policy.hpp"
#include "fuzzyq/problem.hpp"

namespace fuzzyq::cli {

// Where a command gets its solved theta: a saved solution (--solution DIR, which also names the
// problem) or a bare .npy file (--theta FILE with --problem).
struct PolicySourceArgs {
  std::string problem = "navigation-uniform";
  std::filesystem::path theta;
  std::filesystem::path solution;
  std::string variant;  // of the solution; empty: serial when present
};

void add_policy_source_options(CLI::App& cmd, PolicySourceArgs& args);

struct PolicySource {
  Problem problem;
  std::vector<double> theta;
  nlohmann::json solution;  // results.json of the solution, or null for --theta
};

// Exactly one of --solution and --theta; UsageError otherwise or when the source is unusable.
[[nodiscard]] PolicySource load_policy_source(const PolicySourceArgs& args);

// "crisp" or "interpolated" (UsageError naming --policy otherwise). The policy refers to `problem`.
[[nodiscard]] std::unique_ptr<Policy> make_policy(const std::string& kind, const Problem& problem,
                                                  const std::vector<double>& theta);

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#include "policy_source.hpp"

#include <fmt/format.h>

#include "cli_parse.hpp"
#include "fuzzyq/npy.hpp"
#include "fuzzyq/problem_registry.hpp"
#include "solution_files.hpp"

namespace fuzzyq::cli {

void add_policy_source_options(CLI::App& cmd, PolicySourceArgs& args) {
  cmd.add_option("--solution", args.solution, "Directory written by fuzzyq solve");
  cmd.add_option("--variant", args.variant, "Which theta of the solution: parallel or serial");
  cmd.add_option("--theta", args.theta, "Instead of --solution: a theta .npy file, with --problem");
  cmd.add_option("--problem", args.problem, "The problem of --theta")->capture_default_str();
}

PolicySource load_policy_source(const PolicySourceArgs& args) {
  if (args.solution.empty() == args.theta.empty()) {
    throw UsageError("give exactly one of --solution DIR and --theta FILE.npy");
  }
  if (!args.solution.empty()) {
    Solution s = load_solution(args.solution, args.variant);
    return {std::move(s.problem), std::move(s.theta), std::move(s.doc)};
  }
  Problem problem = [&] {
    try {
      return make_problem(args.problem);
    } catch (const std::invalid_argument& e) {
      throw UsageError(fmt::format("--problem: {}", e.what()));
    }
  }();
  NpyMatrix m;
  try {
    m = read_npy(args.theta);
  } catch (const std::exception& e) {
    throw UsageError(fmt::format("--theta: {}", e.what()));
  }
  if (m.rows != problem.partition.size() || m.cols != problem.actions.size()) {
    throw UsageError(fmt::format("--theta '{}' has shape ({}, {}) but problem '{}' needs ({}, {})",
                                 args.theta.string(), m.rows, m.cols, problem.name,
                                 problem.partition.size(), problem.actions.size()));
  }
  return {std::move(problem), std::move(m.data), nullptr};
}

std::unique_ptr<Policy> make_policy(const std::string& kind, const Problem& problem,
                                    const std::vector<double>& theta) {
  if (kind == "crisp") return std::make_unique<GreedyPolicy>(problem, theta);
  if (kind == "interpolated") return std::make_unique<InterpolatedPolicy>(problem, theta);
  throw UsageError(fmt::format("--policy '{}' is not one of crisp, interpolated", kind));
}

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#include "policy_source.hpp"

#include <fmt/format.h>

#include "cli_parse.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/npy.hpp"
#include "fuzzyq/solution_verification.hpp"

namespace fuzzyq::cli {

void add_policy_source_options(CLI::App& cmd, PolicySourceArgs& args) {
  cmd.add_option("--solution", args.solution, "Directory written by fuzzyq solve");
  cmd.add_option("--variant", args.variant,
                 "Which variant's theta of the solution (parallel, serial, parallel-self, ...; "
                 "default: serial when it has one, else parallel, else its first)");
  cmd.add_option("--theta", args.theta,
                 "Instead of --solution: a theta .npy file, with --problem or --problem-file");
  add_problem_choice(cmd, args.choice);
}

PolicySource load_policy_source(const PolicySourceArgs& args) {
  if (args.solution.empty() == args.theta.empty()) {
    throw UsageError("give exactly one of --solution DIR and --theta FILE.npy");
  }
  if (!args.solution.empty()) {
    if (!args.choice.problem_file.empty() || !args.choice.grid.empty()) {
      throw UsageError("--solution records its problem: give no --problem-file or --grid with it");
    }
    // The problem comes from the solution itself: its recorded problem file.
    ProblemDefinition def = read_problem_file(args.solution / "results.json", "--solution");
    try {
      Solution s = load_solution(args.solution, def.problem, args.variant);
      // Checked, not believed: the theta against one sweep of its problem under its gamma.
      VerifyOptions check;
      check.variants = {std::string(to_string(s.result().variant))};
      (void)verify_solution(args.solution, def.problem, check);
      def.options = s.result().options;
      std::vector<double> theta = std::move(s.results.at(s.chosen).theta);
      return {std::move(def), std::move(theta), std::move(s)};
    } catch (const std::exception&) {
      rethrow_in("--solution");
    }
  }
  ProblemDefinition def = resolve_problem(args.choice);
  NpyMatrix m;
  try {
    m = read_npy(args.theta);
  } catch (const std::exception&) {
    rethrow_in("--theta");
  }
  const Problem& p = def.problem;
  if (m.rows != p.partition.size() || m.cols != p.actions.size()) {
    throw InputError(fmt::format("--theta '{}' has shape ({}, {}) but problem '{}' needs ({}, {})",
                                 args.theta.string(), m.rows, m.cols, p.name, p.partition.size(),
                                 p.actions.size()));
  }
  try {
    require_finite(m, args.theta);
  } catch (const std::exception&) {
    rethrow_in("--theta");
  }
  return {std::move(def), std::move(m.data), std::nullopt};
}

std::unique_ptr<Policy> make_policy(const std::string& kind, const Problem& problem,
                                    const std::vector<double>& theta) {
  if (kind == "crisp") return std::make_unique<GreedyPolicy>(problem, theta);
  if (kind == "interpolated") return std::make_unique<InterpolatedPolicy>(problem, theta);
  throw UsageError(fmt::format("--policy '{}' is not one of crisp, interpolated", kind));
}

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#include "problem_args.hpp"

#include <fmt/format.h>

#include "cli_parse.hpp"
#include "fuzzyq/problem_registry.hpp"
#include "logging.hpp"

namespace fuzzyq::cli {

void add_problem_options(CLI::App& cmd, ProblemArgs& args) {
  cmd.add_option("--problem", args.problem, "navigation-uniform or navigation-varying")
      ->capture_default_str();
  cmd.add_option("--grid", args.grid,
                 "Replace the centers with N evenly spaced ones per dimension, e.g. 41,41,21,21");
  cmd.add_option("--layout", args.layout, "Transition layout: csr, csr-float, stencil or auto")
      ->capture_default_str();
}

Problem build_problem(const ProblemArgs& args) {
  Problem problem = [&] {
    try {
      return make_problem(args.problem);
    } catch (const std::invalid_argument& e) {
      throw UsageError(fmt::format("--problem: {}", e.what()));
    }
  }();
  if (!args.grid.empty()) {
    problem = with_uniform_grid(std::move(problem),
                                parse_counts(args.grid, "--grid", problem.model->state_dim(), 2));
  }
  return problem;
}

CompileOptions compile_options(const ProblemArgs& args, int threads) {
  CompileOptions options{threads, std::nullopt, compile_progress_logger()};
  if (args.layout != "auto") {
    try {
      options.layout = parse_layout(args.layout);
    } catch (const std::invalid_argument& e) {
      throw UsageError(fmt::format("--layout: {}", e.what()));
    }
  }
  return options;
}

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq::cli {

// The options that choose and compile a problem, shared by the subcommands that compile one.
struct ProblemArgs {
  std::string problem = "navigation-uniform";
  std::string grid;  // empty: the problem's own centers
  std::string layout = "auto";
};

void add_problem_options(CLI::App& cmd, ProblemArgs& args);

// The named problem, with --grid applied; UsageError naming the flag on a bad value.
[[nodiscard]] Problem build_problem(const ProblemArgs& args);

// --layout parsed, threads and progress logging set.
[[nodiscard]] CompileOptions compile_options(const ProblemArgs& args, int threads);

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq::cli {

// The options that choose a problem: a built-in one by name, or a problem file (a .toml file, or
// the results.json of a saved solution, which records its resolved problem file).
struct ProblemChoice {
  std::string problem = "navigation-uniform";
  std::filesystem::path problem_file;
  std::string grid;  // empty: the problem's own centers
};

void add_problem_choice(CLI::App& cmd, ProblemChoice& args);

// The chosen problem, with --grid applied; UsageError naming the flag or the file on a bad value.
[[nodiscard]] ProblemDefinition resolve_problem(const ProblemChoice& args);

// The problem file behind a path that `flag` gave (--problem-file, --solution, --warm-start): the
// file itself, or the problem_file recorded in a results.json. UsageError when a results.json
// recorded none (its model is the user's own C++ class), saying how such a solution is used.
[[nodiscard]] ProblemDefinition read_problem_file(const std::filesystem::path& path,
                                                  const std::string& flag = "--problem-file");

// The options that compile a problem: a choice as above, and the layout.
struct ProblemArgs {
  ProblemChoice choice;
  std::string layout = "auto";
  bool strict_bounds = false;
};

void add_problem_options(CLI::App& cmd, ProblemArgs& args);

// --layout parsed, --strict-bounds, threads and progress logging set.
[[nodiscard]] CompileOptions compile_options(const ProblemArgs& args, int threads);

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#include "problem_args.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli_parse.hpp"
#include "fuzzyq/problems/registry.hpp"
#include "fuzzyq/solution_files.hpp"
#include "fuzzyq/solve_option_table.hpp"
#include "logging.hpp"

namespace fuzzyq::cli {

void add_problem_choice(CLI::App& cmd, ProblemChoice& args) {
  CLI::Option* name =
      cmd.add_option("--problem", args.problem,
                     fmt::format("A built-in problem: {} (`fuzzyq problems` lists them)",
                                 fmt::join(problem_names(), ", ")))
          ->capture_default_str();
  cmd.add_option("--problem-file", args.problem_file,
                 "A problem file (TOML, docs/PROBLEM_FILES.md), or a solution's results.json; "
                 "instead of --problem")
      ->excludes(name);
  cmd.add_option("--grid", args.grid,
                 "Replace the centers with N evenly spaced ones per state dimension, e.g. "
                 "41,41,21,21")
      ->check(non_empty("--grid"));
}

ProblemDefinition read_problem_file(const std::filesystem::path& path, const std::string& flag) {
  try {
    if (path.extension() == ".json") {
      if (path.filename() != "results.json") {
        throw UsageError(
            fmt::format("{} '{}': a .json problem source must be a solution's results.json", flag,
                        path.string()));
      }
      const std::string text = recorded_problem_file(path.parent_path());
      if (text.empty()) {
        throw UsageError(fmt::format(
            "{} '{}': the solution records no problem file: its model is a C++ class of your "
            "own (neither built in nor made of expressions), which only your program can "
            "rebuild. Evaluate and draw it there, through the library: fuzzyq::load_solution, "
            "fuzzyq::evaluate_policy, fuzzyq::figure_data and fuzzyq::draw_figures "
            "(examples/custom-model does)",
            flag, flag == "--problem-file" ? path.string() : path.parent_path().string()));
      }
      return parse_problem_file(text, path.string() + " (its problem_file)");
    }
    return load_problem_file(path);
  } catch (const std::exception&) {
    rethrow_in("");
  }
}

ProblemDefinition resolve_problem(const ProblemChoice& args) {
  ProblemDefinition def = [&] {
    if (!args.problem_file.empty()) return read_problem_file(args.problem_file);
    try {
      return builtin_definition(args.problem);
    } catch (const std::invalid_argument& e) {
      throw UsageError(fmt::format("--problem: {}", e.what()));
    }
  }();
  if (!args.grid.empty()) {
    try {
      def.problem =
          with_uniform_grid(std::move(def.problem),
                            parse_counts(args.grid, "--grid", def.problem.partition.dims(), 2));
    } catch (const std::invalid_argument& e) {
      throw UsageError(fmt::format("--grid: {}", e.what()));
    }
  }
  return def;
}

void add_problem_options(CLI::App& cmd, ProblemArgs& args) {
  add_problem_choice(cmd, args.choice);
  cmd.add_option("--layout", args.layout, option_help(solve_option("layout")))
      ->capture_default_str();
  cmd.add_flag("--strict-bounds", args.strict_bounds, option_help(solve_option("strict_bounds")));
}

CompileOptions compile_options(const ProblemArgs& args, int threads) {
  CompileOptions options;
  options.threads = threads;
  options.on_progress = compile_progress_logger();
  options.strict_bounds = args.strict_bounds;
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

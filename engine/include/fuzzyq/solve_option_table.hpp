// SPDX-License-Identifier: MIT
#pragma once

// The options of a solve, each named once (as HiGHS keeps its options in one table): its Python
// keyword, its command-line flag and its help text. `fuzzyq solve --help` and Python's
// fuzzyq.solve / solve_all (their known keywords, their docstring) read this table, and a test
// lists both front ends and compares them with it. An option that only one front end has says so,
// with the other's way to the same thing.

#include <array>
#include <string>
#include <string_view>

namespace fuzzyq {

struct SolveOptionSpec {
  std::string_view keyword;  // Python's keyword (empty: none, see python)
  std::string_view flag;     // the command line's flag
  // Read through option_help: {variants}, {sweep_orders}, {serial_orders}, {plans}, {layouts} and
  // {certificates} stand for their tables' names with their meanings (fuzzyq/named_values.hpp).
  std::string_view help;
  // Empty when Python takes the keyword; else what Python does instead, for the docs and the test.
  std::string_view python = {};
  // Empty when the command line has the flag; else what it does instead.
  std::string_view cli = {};
};

inline constexpr std::array kSolveOptions = {
    SolveOptionSpec{"problem", "--problem", "A built-in problem (fuzzyq problems lists them)",
                    "fuzzyq.problem(name)"},
    SolveOptionSpec{"problem_file", "--problem-file", "A problem file (.toml) or a results.json",
                    "fuzzyq.problem_file(path)"},
    SolveOptionSpec{"grid", "--grid", "Evenly spaced centers per dimension, e.g. 41,41,21,21",
                    "Problem.with_grid(counts)"},
    SolveOptionSpec{
        "variant", "--variant",
        "{variants}, a comma-separated list of them, both (the paper's parallel and serial) or all "
        "(default: the problem file's [solver] variant; else with --bound the plan's "
        "fastest route to it, recorded in results.json's solve_plan, and otherwise "
        "both)",
        "solve's variant and solve_all's variants, by position"},
    SolveOptionSpec{"gamma", "--gamma", "Discount factor in [0, 1) (default: the problem's)"},
    SolveOptionSpec{"delta", "--delta",
                    "Stop when ||theta_tau - theta_tau-1||_inf <= delta (default: the problem's)"},
    SolveOptionSpec{"max_iter", "--max-iter", "Most sweeps (default: the problem's)"},
    SolveOptionSpec{"bound", "--bound",
                    "Stop when the certified error on ||theta - theta*||_inf is at most this, "
                    "instead of on delta (0: off; default: the problem's); with no variant named, "
                    "by the solve plan's fastest route to it"},
    SolveOptionSpec{"certificate", "--certificate",
                    "What certifies the bound: {certificates}; default: the plan's, contraction "
                    "for named variants"},
    SolveOptionSpec{"threads", "--threads", "oneTBB threads, 0 for all cores"},
    SolveOptionSpec{"serial_order", "--serial-order",
                    "Row order of the serial and block variants: {serial_orders}; default: the "
                    "plan's, else the problem's, else c"},
    SolveOptionSpec{"sweep_order", "--sweep-order",
                    "How the parallel variants sweep the table: {sweep_orders}; stencil layout. "
                    "Every order gives the same theta, bit for bit"},
    SolveOptionSpec{"plan", "--plan",
                    "How sweep order auto chooses: {plans}. Or a solution directory (DIR or "
                    "DIR/results.json; in Python also "
                    "Result.solve_plan's dict): replay the route its solve_plan records, the same "
                    "bits for the same problem, options and threads"},
    SolveOptionSpec{"layout", "--layout",
                    "The compiled table's layout: auto (the stencil where it fits, else csr), "
                    "{layouts}"},
    SolveOptionSpec{"strict_bounds", "--strict-bounds",
                    "Refuse a model whose next states leave the state bounds (by default a "
                    "warning with their count and the first; the problem's out_of_bounds)"},
    SolveOptionSpec{"wisdom", "--wisdom",
                    "Keep what the planner measured in this file (read before the solve, written "
                    "after it): a later solve of the same shape on the same CPU takes the body "
                    "measured then, without trials (docs/FORMATS.md)"},
    SolveOptionSpec{"max_memory", "--max-memory",
                    "Refuse a solve estimated to need more than this (8G, 512M; in Python also "
                    "bytes; default: the memory available)"},
    SolveOptionSpec{"max_sweep_terms", "--max-sweep-terms",
                    "Refuse a table whose one sweep is more than this many corner x action terms "
                    "(rows x corners x actions; default 1e11, tens of seconds per sweep; 0: no "
                    "limit)"},
    SolveOptionSpec{"checkpoint", "--checkpoint",
                    "Keep the solve's state in this directory every checkpoint-every seconds, and "
                    "when it is stopped (SIGINT, SIGTERM, Ctrl-C); resume continues from it"},
    SolveOptionSpec{"checkpoint_every", "--checkpoint-every", "Seconds between checkpoints"},
    SolveOptionSpec{"resume", "--resume",
                    "Continue the solve a checkpoint holds (the same problem and options; a raised "
                    "max-iter continues a capped solve): it ends as the uninterrupted one would"},
    SolveOptionSpec{"warm_grid", "--warm-grid",
                    "Solve this coarser grid first (e.g. 21,21,11,11) and start from its theta, "
                    "interpolated onto the centers"},
    SolveOptionSpec{"warm_variant", "--warm-variant",
                    "The variant of the warm grid's coarse solve (default: the plan's, else each "
                    "variant's own); parallel stops it on the span certificate"},
    SolveOptionSpec{
        "warm_start", "--warm-start",
        "Start from a saved solution (a directory) of the same model and actions on any "
        "grid, interpolated onto the centers"},
    SolveOptionSpec{"mat", "--mat",
                    "Also write DIR/solution.mat for MATLAB and Octave: theta in the toolbox's "
                    "index order (docs/FORMATS.md)",
                    "scipy.io.savemat with Result.theta"},
    SolveOptionSpec{"save_table", "--save-table",
                    "Also write the compiled model to DIR/table, for --table later",
                    "t = fuzzyq.compile(problem); fuzzyq.save_table(t, dir); fuzzyq.solve(t)"},
    SolveOptionSpec{
        "table", "--table",
        "Solve a compiled model saved by --save-table or fuzzyq compile instead of "
        "compiling (the same problem)",
        "fuzzyq.solve(fuzzyq.load_table(dir, problem)): a Table in the problem's place"},
    SolveOptionSpec{"out", "--out", "Directory for results.json and theta-*.npy",
                    "fuzzyq.save(dir, results)"},
    SolveOptionSpec{"theta0", "",
                    "theta_0 (states x actions, any float array): start from it (solve only)", "",
                    "--warm-start DIR (a saved solution, interpolated onto the centers)"},
    SolveOptionSpec{"progress", "",
                    "Called after every sweep with a dict (variant, iteration, delta, "
                    "target_delta, seconds, max_iterations); False stops the solve",
                    "", "the progress line on a terminal, and -v's log of every sweep"},
};

// The option whose keyword this is; std::logic_error when there is none (a front end's typo,
// caught by the tests).
[[nodiscard]] const SolveOptionSpec& solve_option(std::string_view keyword);

// The option's help text with its tables' names in place: what --help and Python's docstrings say.
[[nodiscard]] std::string option_help(const SolveOptionSpec& option);

// Who asks, for how a message names an option.
enum class FrontEnd { command_line, python };

// Option `keyword` as the front end spells it: "--warm-grid" or "warm_grid".
[[nodiscard]] std::string_view option_name(FrontEnd front, std::string_view keyword);

// Option `keyword` with `value`, as the front end spells it: "--warm-grid '21,21,11,11'" on the
// command line, "warm_grid = 21,21,11,11" in Python, where a str value is quoted as Python
// writes it (`is_str`: "warm_variant = 'serial'").
[[nodiscard]] std::string option_text(FrontEnd front, std::string_view keyword,
                                      std::string_view value, bool is_str = false);

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#include "solve_command.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <vector>

#include "cli_parse.hpp"
#include "fuzzyq/solution_files.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/table_files.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "logging.hpp"
#include "problem_args.hpp"

namespace fuzzyq::cli {

namespace {

// The process's peak resident memory so far (Linux reports kilobytes).
std::size_t peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;
}

struct SolveArgs {
  ProblemArgs problem;
  std::string variant = "both";
  // Unset: the problem's own (the file's, or the built-in problem's defaults).
  std::optional<double> gamma;
  std::optional<double> delta;
  std::optional<int> max_iter;
  int threads = 0;
  std::string serial_order = "c";
  std::filesystem::path out = "fuzzyq-results";
  bool save_table = false;
  std::filesystem::path table;  // load instead of compiling
};

std::vector<Variant> chosen_variants(const std::string& text) {
  if (text == "both") return {Variant::parallel, Variant::serial};
  try {
    return {parse_variant(text)};
  } catch (const std::invalid_argument&) {
    throw UsageError(fmt::format("--variant '{}' is not one of parallel, serial, both", text));
  }
}

void print_table(const std::vector<SolveResult>& results, double compile_s) {
  std::string head = fmt::format("{:<22}", "");
  for (const auto& r : results) head += fmt::format("{:>16}", to_string(r.variant));
  fmt::print("{}\n", head);
  const auto row = [&](const char* name, auto&& cell) {
    std::string line = fmt::format("{:<22}", name);
    for (const auto& r : results) line += fmt::format("{:>16}", cell(r));
    fmt::print("{}\n", line);
  };
  row("iterations", [](const SolveResult& r) { return fmt::format("{}", r.iterations); });
  row("stop reason", [](const SolveResult& r) { return std::string(to_string(r.stop_reason)); });
  row("final delta", [](const SolveResult& r) { return fmt::format("{:.6g}", r.final_delta()); });
  row("bound on error",
      [](const SolveResult& r) { return fmt::format("{:.6g}", r.error_bound()); });
  row("threads", [](const SolveResult& r) { return fmt::format("{}", r.threads); });
  row("compile seconds", [&](const SolveResult&) { return fmt::format("{:.4f}", compile_s); });
  row("solve ns per row", [](const SolveResult& r) {
    return fmt::format(
        "{:.2f}", 1e9 * r.seconds /
                      (static_cast<double>(r.iterations) * static_cast<double>(r.theta.size())));
  });
  row("solve seconds", [](const SolveResult& r) { return fmt::format("{:.4f}", r.seconds); });
}

// The problem's solver settings with the command line's on top.
SolverOptions solver_options(const SolveArgs& args, const ProblemDefinition& def) {
  SolverOptions o = def.options;
  if (args.gamma) o.gamma = *args.gamma;
  if (args.delta) o.delta = *args.delta;
  if (args.max_iter) o.max_iter = *args.max_iter;
  o.threads = args.threads;
  try {
    o.serial_order = parse_serial_order(args.serial_order);
    validate(o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return o;
}

void run_solve(const SolveArgs& args) {
  const std::vector<Variant> variants = chosen_variants(args.variant);
  ProblemDefinition def = resolve_problem(args.problem.choice);
  def.options = solver_options(args, def);
  const Problem& problem = def.problem;
  const CompileOptions compile_opts = compile_options(args.problem, args.threads);
  // What rebuilds this problem later, from results.json alone (empty for a model no file can
  // describe).
  std::string problem_file;
  try {
    problem_file = to_problem_file(def);
  } catch (const std::invalid_argument& e) {
    spdlog::warn("{}; the solution will not record a problem file", e.what());
  }

  const auto start = std::chrono::steady_clock::now();
  const CompiledModel table = [&] {
    if (args.table.empty()) return compile_model(problem, compile_opts);
    try {
      return read_table(args.table, problem);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }();
  if (!args.table.empty()) spdlog::info("loaded the compiled model from {}", args.table.string());
  const double compile_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<SolveResult> results;
  for (Variant v : variants) {
    spdlog::info("solving {} with {} fuzzy Q-iteration (gamma {}, delta {}{})", problem.name,
                 to_string(v), def.options.gamma, def.options.delta,
                 v == Variant::serial
                     ? fmt::format(", {} order", to_string(def.options.serial_order))
                     : std::string());
    results.push_back(solve(table, v, def.options, solve_progress_logger()));
    const SolveResult& r = results.back();
    if (!r.converged()) {
      spdlog::warn("{} stopped after {} iterations ({}) with delta {} > {}", to_string(v),
                   r.iterations, to_string(r.stop_reason), r.final_delta(), def.options.delta);
    }
  }
  print_table(results, compile_s);
  spdlog::info("compiled model {:.1f} MiB ({}), peak memory {:.1f} MiB", table.bytes() / 1048576.0,
               to_string(table.layout()), peak_rss_bytes() / 1048576.0);

  // Everything is computed; only now touch the output directory.
  nlohmann::json extra = {
      {"threads_requested", args.threads},
      {"compile",
       {{"seconds", compile_s},
        {"rows", table.rows()},
        {"rows_per_second", static_cast<double>(table.rows()) / std::max(compile_s, 1e-9)},
        {"bytes", table.bytes()},
        {"bytes_per_row", static_cast<double>(table.bytes()) / static_cast<double>(table.rows())},
        {"layout", std::string(to_string(table.layout()))},
        {"loaded_from",
         args.table.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.table.string())}}}};
  if (args.save_table) {
    write_table(args.out / "table", problem, table, nlohmann::json{{"seconds", compile_s}}.dump());
    extra["table_dir"] = "table";
  }
  extra["peak_rss_bytes"] = peak_rss_bytes();
  save_solution(args.out, problem, results, problem_file, extra.dump());
  spdlog::info("wrote {}", (args.out / "results.json").string());
}

}  // namespace

void add_solve_command(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand("solve", "Compile a problem and run fuzzy Q-iteration");
  add_problem_options(*cmd, args->problem);
  cmd->add_option("--variant", args->variant, "parallel, serial or both")->capture_default_str();
  cmd->add_option("--gamma", args->gamma, "Discount factor in [0, 1) (default: the problem's)");
  cmd->add_option("--delta", args->delta,
                  "Stop when ||theta_tau - theta_tau-1||_inf <= delta (default: the problem's)");
  cmd->add_option("--max-iter", args->max_iter, "Most sweeps (default: the problem's)");
  cmd->add_option("--threads", args->threads, "oneTBB threads, 0 for all cores")
      ->capture_default_str();
  cmd->add_option("--serial-order", args->serial_order,
                  "Row order of the serial variant: c (last dimension fastest) or matlab (first "
                  "dimension fastest, as the toolbox)")
      ->capture_default_str();
  cmd->add_flag("--save-table", args->save_table,
                "Also write the compiled model to DIR/table, for --table later");
  cmd->add_option("--table", args->table,
                  "Solve a compiled model saved by --save-table or fuzzyq compile instead of "
                  "compiling (the same problem)");
  cmd->add_option("--out", args->out, "Directory for results.json and theta-*.npy")
      ->capture_default_str();
  cmd->callback([args] { run_solve(*args); });
}

}  // namespace fuzzyq::cli

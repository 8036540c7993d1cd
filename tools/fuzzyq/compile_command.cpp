// SPDX-License-Identifier: MIT
#include "compile_command.hpp"

#include <spdlog/spdlog.h>
#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_parse.hpp"
#include "fuzzyq/memory.hpp"
#include "fuzzyq/table_files.hpp"
#include "fuzzyq/thread_count.hpp"
#include "problem_args.hpp"

namespace fuzzyq::cli {

namespace {

struct CompileArgs {
  ProblemArgs problem;
  int threads = 0;
  std::filesystem::path out = "fuzzyq-table";
  std::string max_memory;  // empty: the memory available
};

void run_compile(const CompileArgs& args) {
  const int threads = usable_threads(args.threads, false);
  const ThreadCap thread_cap(threads);
  check_output_dir(args.out, "--out", "table.json");
  const ProblemDefinition def = resolve_problem(args.problem.choice);
  const CompileOptions options = compile_options(args.problem, threads);
  const MemoryNeed need = solve_memory_need(
      def.problem, options.layout.value_or(auto_layout(def.problem)), {}, SolverOptions{});
  check_memory(need.bytes, need.detail, args.max_memory);
  const auto start = std::chrono::steady_clock::now();
  const CompiledModel model = compile_model(def.problem, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  write_table(args.out, def.problem, model, nlohmann::json{{"seconds", seconds}}.dump());
  spdlog::info("wrote {}", (args.out / "table.json").string());
}

}  // namespace

void add_compile_command(CLI::App& app) {
  auto args = std::make_shared<CompileArgs>();
  CLI::App* cmd =
      app.add_subcommand("compile", "Compile a problem and export its transition table");
  add_problem_options(*cmd, args->problem);
  cmd->add_option("--threads", args->threads, "oneTBB threads, 0 for all cores")
      ->capture_default_str();
  cmd->add_option("--max-memory", args->max_memory,
                  "Refuse a compile estimated to need more than this (8G, 512M; default: the "
                  "memory available)");
  cmd->add_option("--out", args->out, "Directory for table.json and the .npy arrays")
      ->capture_default_str();
  cmd->callback([args] { run_compile(*args); });
}

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#include "study_args.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <stdexcept>
#include <vector>

#include "cli_parse.hpp"
#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/memory.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq::cli {

void add_study_args(CLI::App& cmd, StudyArgs& args) {
  cmd.add_option("--eval-points", args.eval_points,
                 "Evaluation points per dimension (none on a centre)")
      ->capture_default_str();
  cmd.add_option("--bound", args.bound,
                 "Each solve's certified bound (default 1e-6 of max_abs_reward / (1 - gamma))");
  cmd.add_option("--variant", args.variant, "The variant that solves")->capture_default_str();
  cmd.add_option("--threads", args.threads, "oneTBB threads, 0 for all cores")
      ->capture_default_str();
  cmd.add_option("--out", args.out, "JSON file to write")->capture_default_str();
  cmd.add_option("--csv", args.csv, "CSV file to write, one row per grid");
  cmd.add_option("--max-memory", args.max_memory,
                 "Refuse a reference estimated to need more than this (default: the memory "
                 "available)");
}

Variant check_study_args(const StudyArgs& args) {
  check_output_files(args.out, args.csv);
  try {
    return parse_variant(args.variant);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("--variant: {}", e.what()));
  }
}

void check_reference_memory(const Problem& problem, std::size_t reference, Variant variant,
                            const SolverOptions& options, const std::string& max_memory) {
  Problem finest = problem;
  try {
    finest =
        with_uniform_grid(problem, std::vector<std::size_t>(problem.partition.dims(), reference));
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("--reference {}: {}", reference, e.what()));
  }
  const MemoryNeed need = solve_memory_need(finest, auto_layout(finest), {variant}, options);
  check_memory(need.bytes,
               fmt::format("the reference on {} centres per dimension: {}", reference, need.detail),
               max_memory);
}

void write_study_outputs(const StudyArgs& args, const nlohmann::json& doc, const std::string& csv) {
  std::vector<FileWriter> files{{args.out, [&](std::ostream& f) { f << doc.dump(2) << '\n'; }}};
  if (!args.csv.empty()) files.push_back({args.csv, [&](std::ostream& f) { f << csv; }});
  write_files_atomically(files);
  for (const FileWriter& f : files) spdlog::info("wrote {}", f.first.string());
}

}  // namespace fuzzyq::cli

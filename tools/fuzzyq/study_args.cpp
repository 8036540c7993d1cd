// SPDX-License-Identifier: MIT
#include "study_args.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>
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
      ->check(CLI::Range(std::size_t{2}, kMaxCentersPerDimension))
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

void check_study_memory(const Problem& problem, std::size_t reference, std::size_t eval_points,
                        std::size_t starts, Variant variant, const SolverOptions& options,
                        const std::string& max_memory) {
  const std::size_t dims = problem.partition.dims(), actions = problem.actions.size();
  const auto states = [&](std::size_t n) {
    return grid_state_count(std::vector<std::size_t>(dims, n));
  };
  const auto times = [](std::size_t a, std::size_t b) {
    return b != 0 && a > std::numeric_limits<std::size_t>::max() / b
               ? std::numeric_limits<std::size_t>::max()
               : a * b;
  };
  // The evaluation points hold Q there for the reference, each grid and its interpolant (4 values
  // per point and action), the starts their outcomes under the four policies compared.
  const std::size_t eval_bytes = times(times(states(eval_points), actions), 4 * sizeof(double));
  const MemoryNeed start_need = evaluation_memory_need(states(starts), dims, 4);
  // The reference's thetas alone, before its partition is built: a reference of 10^8 centres
  // per dimension is refused by arithmetic, not by building its 10^8 centres first.
  const std::size_t theta_bytes = times(times(states(reference), actions), 3 * sizeof(double));
  const auto parts = [&](std::size_t solve_bytes, const std::string& solve_detail) {
    const std::size_t total = std::max(solve_bytes, eval_bytes) >
                                      std::numeric_limits<std::size_t>::max() - start_need.bytes
                                  ? std::numeric_limits<std::size_t>::max()
                                  : std::max(solve_bytes, eval_bytes) + start_need.bytes;
    check_memory(total,
                 fmt::format("the reference on {} centres per dimension: {}; {} evaluation points "
                             "per dimension: {:.2f} GiB; {}",
                             reference, solve_detail, eval_points,
                             static_cast<double>(eval_bytes) / (1024.0 * 1024.0 * 1024.0),
                             start_need.detail),
                 max_memory);
  };
  parts(theta_bytes, fmt::format("theta {:.2f} GiB at least",
                                 static_cast<double>(theta_bytes) / (1024.0 * 1024.0 * 1024.0)));
  Problem finest = problem;
  try {
    finest = with_uniform_grid(problem, std::vector<std::size_t>(dims, reference));
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("--reference {}: {}", reference, e.what()));
  }
  const MemoryNeed need = solve_memory_need(finest, auto_layout(finest), {variant}, options);
  parts(need.bytes, need.detail);
}

void write_study_outputs(const StudyArgs& args, const nlohmann::json& doc, const std::string& csv) {
  std::vector<FileWriter> files{{args.out, [&](std::ostream& f) { f << doc.dump(2) << '\n'; }}};
  if (!args.csv.empty()) files.push_back({args.csv, [&](std::ostream& f) { f << csv; }});
  write_files_atomically(files);
  for (const FileWriter& f : files) spdlog::info("wrote {}", f.first.string());
}

}  // namespace fuzzyq::cli

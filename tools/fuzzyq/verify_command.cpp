// SPDX-License-Identifier: MIT
#include "verify_command.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli_parse.hpp"
#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/solution_verification.hpp"
#include "fuzzyq/thread_count.hpp"
#include "problem_args.hpp"

namespace fuzzyq::cli {

namespace {

struct VerifyArgs {
  std::filesystem::path solution;
  std::vector<std::string> variants;
  std::string table_rows = "all";
  int threads = 0;
  std::filesystem::path out;
};

void run_verify(const VerifyArgs& args) {
  if (!args.out.empty()) check_output_files(args.out, {});
  VerifyOptions o;
  o.variants = args.variants;
  if (args.table_rows != "all") {
    const std::vector<std::size_t> n = parse_counts(args.table_rows, "--table-rows", 1, 1);
    o.table_rows = n[0];
  } else {
    o.table_rows = 0;
  }
  o.threads = usable_threads(args.threads, false);
  const ThreadCap thread_cap(o.threads);
  const ProblemDefinition def = read_problem_file(args.solution / "results.json", "--solution");
  SolutionVerdict v;
  try {
    v = verify_solution(args.solution, def.problem, o);
  } catch (const std::exception&) {
    rethrow_in("--solution");
  }
  nlohmann::json variants = nlohmann::json::object();
  for (const VariantVerdict& r : v.variants) {
    variants[r.variant] = {{"gamma", r.gamma},
                           {"residual", r.theta.residual},
                           {"recorded_bound", r.theta.claimed_bound},
                           {"lower_bound", r.theta.lower_bound},
                           {"certified_bound", r.theta.certified_bound},
                           {"seconds", r.theta.seconds}};
  }
  const nlohmann::json doc = {{"solution", args.solution.string()},
                              {"verified", true},
                              {"table",
                               {{"source", v.table_saved ? "saved" : "compiled"},
                                {"rows", v.table_saved ? v.table.rows : 0},
                                {"rows_checked", v.table.rows_checked},
                                {"seconds", v.table_seconds}}},
                              {"variants", variants}};
  const std::string text = doc.dump(2) + "\n";
  if (!args.out.empty()) {
    write_file_atomically(args.out, [&](std::ostream& f) { f << text; });
    spdlog::info("wrote {}", args.out.string());
  }
  std::cout << text;
}

}  // namespace

void add_verify_command(CLI::App& app) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "verify",
      "Check a saved solution against what can be recomputed: its table's rows against the model, "
      "every theta against one sweep under its recorded gamma (status 3 when a record is false)");
  cmd->add_option("--solution", args->solution, "Directory written by fuzzyq solve")->required();
  cmd->add_option("--variant", args->variants, "The variants to check (default: every one saved)");
  cmd->add_option("--table-rows", args->table_rows,
                  "Rows of a saved table recompiled from the model and compared: a count, or all")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "oneTBB threads, 0 for all cores")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Also write the verdict (JSON) to this file");
  cmd->callback([args] { run_verify(*args); });
}

}  // namespace fuzzyq::cli

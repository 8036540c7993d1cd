// SPDX-License-Identifier: MIT
#include "study_command.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_parse.hpp"
#include "fuzzyq/consistency_study.hpp"
#include "fuzzyq/thread_count.hpp"
#include "problem_args.hpp"
#include "study_args.hpp"

namespace fuzzyq::cli {

namespace {

struct ConsistencyArgs {
  ProblemChoice problem;
  std::string grids = "5:65";
  std::size_t reference = 0;  // 0: 8 times the finest grid's cells, plus one
  std::size_t starts = 11;
  double epsilon = 0.01;
  StudyArgs study{.out = "consistency.json"};
};

// "5:65" -> 5, 9, 17, 33, 65 (each grid's cells doubled, so that every grid's centres are the
// next one's); "5,9,13" as given.
std::vector<std::size_t> parse_grids(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return parse_counts(text, "--grids", 0, 2);
  const auto ends =
      parse_counts(text.substr(0, colon) + "," + text.substr(colon + 1), "--grids", 2, 2);
  if (ends[1] <= ends[0]) {
    throw UsageError(
        fmt::format("--grids '{}': the last grid must have more centres than the "
                    "first",
                    text));
  }
  std::vector<std::size_t> out;
  for (std::size_t n = ends[0]; n <= ends[1]; n = 2 * n - 1) out.push_back(n);
  return out;
}

nlohmann::json rate(double r) { return std::isfinite(r) ? nlohmann::json(r) : nullptr; }

void run_consistency(const ConsistencyArgs& args) {
  const int threads = usable_threads(args.study.threads, false);
  const ThreadCap thread_cap(threads);
  ConsistencyOptions o;
  o.variant = check_study_args(args.study);
  const ProblemDefinition def = resolve_problem(args.problem);
  o.grids = parse_grids(args.grids);
  o.reference = args.reference != 0 ? args.reference : 8 * (o.grids.back() - 1) + 1;
  o.eval_points = args.study.eval_points;
  o.starts = args.starts;
  o.epsilon = args.epsilon;
  // Before any work, as evaluate checks it: a non-finite precision would give a one-step horizon
  // and report every return gap as 0.
  if (!(o.epsilon > 0.0) || !std::isfinite(o.epsilon))
    throw UsageError(fmt::format("--epsilon {} must be a positive number", o.epsilon));
  o.bound = args.study.bound;
  o.threads = threads;
  SolverOptions options = def.options;
  options.threads = threads;
  ConsistencyStudy s;
  try {
    validate(o, def.problem.partition.dims());
    check_study_memory(def.problem, o.reference, o.eval_points, o.starts, o.variant, options,
                       args.study.max_memory);
    s = study_consistency(def.problem, options, o,
                          [](const std::string& what) { spdlog::info("{}", what); });
  } catch (const std::invalid_argument& e) {
    throw_for_flag(e, {{"grids", "--grids"},
                       {"reference", "--reference"},
                       {"eval_points", "--eval-points"},
                       {"starts", "--starts"}});
  }

  nlohmann::json grids = nlohmann::json::array(), actions = nlohmann::json::array();
  for (std::size_t j = 0; j < def.problem.actions.size(); ++j)
    actions.push_back(def.problem.actions.action(j));
  std::ostringstream csv;
  csv << "centers,spacing,relative_spacing,sweeps,seconds,q_error_max,q_error_mean,epsilon_"
         "estimate,"
         "a_priori_bound,return_gap_crisp_mean,return_gap_crisp_worst,"
         "return_gap_interpolated_mean,return_gap_interpolated_worst\n";
  fmt::print("{:>8}{:>12}{:>8}{:>10}{:>14}{:>14}{:>14}{:>14}\n", "centres", "spacing", "sweeps",
             "seconds", "Q error max", "Q error mean", "a-priori", "crisp gap");
  for (const GridAccuracy& g : s.grids) {
    grids.push_back({{"centers", g.centers},
                     {"spacing", g.spacing},
                     {"relative_spacing", g.relative_spacing},
                     {"sweeps", g.sweeps},
                     {"seconds", g.seconds},
                     {"q_error_max", g.q_error_max},
                     {"q_error_mean", g.q_error_mean},
                     {"q_error_max_per_action", g.q_error_max_per_action},
                     {"q_error_mean_per_action", g.q_error_mean_per_action},
                     {"epsilon_estimate", g.epsilon_estimate},
                     {"a_priori_bound", g.a_priori_bound},
                     {"return_gap",
                      {{"crisp",
                        {{"mean", g.crisp.mean},
                         {"worst", g.crisp.worst},
                         {"mean_return", g.crisp.mean_return}}},
                       {"interpolated",
                        {{"mean", g.interpolated.mean},
                         {"worst", g.interpolated.worst},
                         {"mean_return", g.interpolated.mean_return}}}}}});
    csv << fmt::format(
        "{},{:.17g},{:.17g},{},{:.6g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},"
        "{:.17g},{:.17g}\n",
        g.centers, g.spacing, g.relative_spacing, g.sweeps, g.seconds, g.q_error_max,
        g.q_error_mean, g.epsilon_estimate, g.a_priori_bound, g.crisp.mean, g.crisp.worst,
        g.interpolated.mean, g.interpolated.worst);
    fmt::print("{:>8}{:>12.5g}{:>8}{:>10.2f}{:>14.5g}{:>14.5g}{:>14.5g}{:>14.5g}\n", g.centers,
               g.spacing, g.sweeps, g.seconds, g.q_error_max, g.q_error_mean, g.a_priori_bound,
               g.crisp.mean);
  }
  fmt::print(
      "reference {} centres per dimension, its error about {:.3g} (against {}); rates: Q "
      "max {:.3g}, Q mean {:.3g}, return gap {:.3g}\n",
      s.reference, s.reference_error, s.reference_coarse, s.rate_q_max, s.rate_q_mean,
      s.rate_return_gap);
  const nlohmann::json doc = {{"study", "consistency"},
                              {"problem", s.problem},
                              {"gamma", s.gamma},
                              {"q_scale", s.q_scale},
                              {"variant", std::string(to_string(s.variant))},
                              {"actions", actions},
                              {"solve_bound", s.bound},
                              {"reference",
                               {{"centers", s.reference},
                                {"coarse_centers", s.reference_coarse},
                                {"error", s.reference_error},
                                {"error_mean", s.reference_error_mean},
                                {"sweeps", s.reference_sweeps},
                                {"seconds", s.reference_seconds}}},
                              {"eval_points_per_dim", s.eval_points},
                              {"starts_per_dim", s.starts},
                              {"return_horizon", s.horizon},
                              {"epsilon", args.epsilon},
                              {"grids", grids},
                              {"rates",
                               {{"q_error_max", rate(s.rate_q_max)},
                                {"q_error_mean", rate(s.rate_q_mean)},
                                {"return_gap_crisp_mean", rate(s.rate_return_gap)}}}};
  write_study_outputs(args.study, doc, csv.str());
}

}  // namespace

void add_study_command(CLI::App& app) {
  CLI::App* study = app.add_subcommand("study", "Accuracy studies (docs/ACCURACY.md)");
  study->require_subcommand(1);
  auto args = std::make_shared<ConsistencyArgs>();
  CLI::App* cmd = study->add_subcommand(
      "consistency",
      "Solve on a sequence of grids and measure each against a fine reference: the Q error, the "
      "return gap, the paper's a-priori bound, the rates");
  add_problem_choice(*cmd, args->problem);
  cmd->add_option("--grids", args->grids,
                  "The grids' centres per dimension: FIRST:LAST (cells doubled each time: 5:65 is "
                  "5, 9, 17, 33, 65) or a list")
      ->capture_default_str();
  cmd->add_option("--reference", args->reference,
                  "The reference's centres per dimension (default: 8 times the finest grid's "
                  "cells, plus one); a second reference on about half of them gives its error")
      ->check(CLI::Range(std::size_t{0}, kMaxCentersPerDimension));
  cmd->add_option("--starts", args->starts, "Starts per dimension for the return gaps")
      ->check(CLI::Range(std::size_t{1}, kMaxCentersPerDimension))
      ->capture_default_str();
  cmd->add_option("--epsilon", args->epsilon, "Precision of each discounted return")
      ->capture_default_str();
  add_study_args(*cmd, args->study);
  cmd->callback([args] { run_consistency(*args); });
  add_refine_study(*study);
}

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_parse.hpp"
#include "fuzzyq/refinement_study.hpp"
#include "fuzzyq/thread_count.hpp"
#include "problem_args.hpp"
#include "study_args.hpp"
#include "study_command.hpp"

namespace fuzzyq::cli {

namespace {

struct RefineArgs {
  ProblemChoice problem;
  double target = 0.0;
  std::string start = "5";
  std::size_t max_states = 0;
  double mark = 0.5;
  std::string score = "max";
  int max_rounds = 100;
  std::size_t reference = 513;
  std::size_t max_uniform_states = 0;
  StudyArgs study{.out = "refine.json"};
};

std::string joined(const std::vector<std::size_t>& v) {
  return fmt::format("{}", fmt::join(v, "x"));
}

nlohmann::json reached(const Reached& r) {
  if (!r.reached) return nullptr;
  return {{"states", r.states}, {"seconds", r.seconds}};
}

void run_refine(const RefineArgs& args) {
  const int threads = usable_threads(args.study.threads, false);
  const ThreadCap thread_cap(threads);
  RefinementStudyOptions o;
  o.refine.variant = check_study_args(args.study);
  const ProblemDefinition def = resolve_problem(args.problem);
  const std::size_t dims = def.problem.partition.dims();
  std::vector<std::size_t> start = parse_counts(args.start, "--start", 0, 3);
  if (start.size() == 1) start.assign(dims, start.front());
  o.refine.start = start;
  o.refine.target = args.target;
  o.refine.max_states = args.max_states;
  o.refine.mark = args.mark;
  o.refine.score = args.score == "mean" ? RefineScore::mean : RefineScore::max;
  o.refine.max_rounds = args.max_rounds;
  o.refine.bound = args.study.bound;
  o.refine.threads = threads;
  o.reference = args.reference;
  o.eval_points = args.study.eval_points;
  o.max_uniform_states = args.max_uniform_states;
  SolverOptions options = def.options;
  options.threads = threads;
  check_study_memory(def.problem, o.reference, o.eval_points, 0, o.refine.variant, options,
                     args.study.max_memory);

  RefinementStudy s;
  try {
    s = study_refinement(def.problem, options, o,
                         [](const std::string& what) { spdlog::info("{}", what); });
  } catch (const std::invalid_argument& e) {
    throw_for_flag(e, {{"target", "--target"},
                       {"start", "--start"},
                       {"mark", "--mark"},
                       {"max_rounds", "--max-rounds"},
                       {"max_states", "--max-states"},
                       {"reference", "--reference"},
                       {"eval_points", "--eval-points"}});
  }

  nlohmann::json rounds = nlohmann::json::array(), uniform = nlohmann::json::array();
  std::ostringstream csv;
  csv << "kind,centers,states,sweeps,seconds,estimate,q_error_max,q_error_mean\n";
  fmt::print("{:>10}{:>14}{:>9}{:>8}{:>10}{:>14}{:>14}{:>14}\n", "", "centres", "states", "sweeps",
             "seconds", "estimate", "Q error max", "Q error mean");
  for (const MeasuredRound& m : s.rounds) {
    const RefineRound& r = m.round;
    rounds.push_back({{"centers", r.centers},
                      {"states", r.states},
                      {"sweeps", r.sweeps},
                      {"seconds", r.seconds},
                      {"residual", r.residual},
                      {"estimate", r.estimate},
                      {"inserted", r.inserted},
                      {"q_error_max", m.q_error_max},
                      {"q_error_mean", m.q_error_mean}});
    csv << fmt::format("refined,{},{},{},{:.6g},{:.17g},{:.17g},{:.17g}\n", joined(r.centers),
                       r.states, r.sweeps, r.seconds, r.estimate, m.q_error_max, m.q_error_mean);
    fmt::print("{:>10}{:>14}{:>9}{:>8}{:>10.3f}{:>14.5g}{:>14.5g}{:>14.5g}\n", "refined",
               joined(r.centers), r.states, r.sweeps, r.seconds, r.estimate, m.q_error_max,
               m.q_error_mean);
  }
  for (const UniformGrid& u : s.uniform) {
    uniform.push_back({{"centers", u.centers},
                       {"states", u.states},
                       {"sweeps", u.sweeps},
                       {"seconds", u.seconds},
                       {"q_error_max", u.q_error_max},
                       {"q_error_mean", u.q_error_mean}});
    csv << fmt::format("uniform,{},{},{},{:.6g},,{:.17g},{:.17g}\n", u.centers, u.states, u.sweeps,
                       u.seconds, u.q_error_max, u.q_error_mean);
    fmt::print("{:>10}{:>14}{:>9}{:>8}{:>10.3f}{:>14}{:>14.5g}{:>14.5g}\n", "uniform", u.centers,
               u.states, u.sweeps, u.seconds, "", u.q_error_max, u.q_error_mean);
  }
  const auto says = [](const Reached& r) {
    return r.reached ? fmt::format("{} states ({:.3f} s)", r.states, r.seconds)
                     : std::string("none within the cap");
  };
  fmt::print(
      "refined: {} states in {:.3f} s ({}); as accurate in the max: uniform {}; in the mean: "
      "uniform {}\n",
      s.rounds.back().round.states, s.refine_seconds, s.stop, says(s.uniform_for_max),
      says(s.uniform_for_mean));
  nlohmann::json centers = nlohmann::json::array();
  for (const auto& c : s.centers) centers.push_back(c);
  const nlohmann::json doc = {
      {"study", "refine"},
      {"problem", s.problem},
      {"gamma", s.gamma},
      {"q_scale", s.q_scale},
      {"variant", std::string(to_string(o.refine.variant))},
      {"target", s.target},
      {"mark", o.refine.mark},
      {"score", args.score},
      {"reached_target", s.reached_target},
      {"stop", s.stop},
      {"reference",
       {{"centers", s.reference},
        {"coarse_centers", s.reference_coarse},
        {"error", s.reference_error},
        {"error_mean", s.reference_error_mean}}},
      {"eval_points_per_dim", s.eval_points},
      {"rounds", rounds},
      {"refined_centers", centers},
      {"uniform", uniform},
      {"refine_seconds", s.refine_seconds},
      {"uniform_as_accurate",
       {{"max", reached(s.uniform_for_max)}, {"mean", reached(s.uniform_for_mean)}}}};
  write_study_outputs(args.study, doc, csv.str());
}

}  // namespace

void add_refine_study(CLI::App& study) {
  auto args = std::make_shared<RefineArgs>();
  CLI::App* cmd = study.add_subcommand(
      "refine",
      "Refine the centres where the Bellman residual is largest until an estimated error, and "
      "compare with uniform grids: states and seconds for the same accuracy");
  add_problem_choice(*cmd, args->problem);
  cmd->add_option("--target", args->target,
                  "Stop once the estimated Q error (the largest midpoint residual / (1 - gamma)) "
                  "is at most this, in Q's units")
      ->required();
  cmd->add_option("--start", args->start,
                  "The first grid's centres per dimension: one count for all, or one per dimension")
      ->capture_default_str();
  cmd->add_option("--max-states", args->max_states, "The budget of states (default 65^d)");
  cmd->add_option("--mark", args->mark,
                  "Split every interval whose residual is at least this fraction of the largest")
      ->capture_default_str();
  cmd->add_option("--score", args->score,
                  "An interval's score: the largest or the mean residual over its hyperplane")
      ->check(CLI::IsMember({"max", "mean"}))
      ->capture_default_str();
  cmd->add_option("--max-rounds", args->max_rounds, "The most refinement rounds")
      ->capture_default_str();
  cmd->add_option("--reference", args->reference,
                  "The reference's centres per dimension; a second on about half gives its error")
      ->check(CLI::Range(std::size_t{2}, kMaxCentersPerDimension))
      ->capture_default_str();
  cmd->add_option("--max-uniform-states", args->max_uniform_states,
                  "The largest uniform grid compared (default 4 times the refined grid's states)");
  add_study_args(*cmd, args->study);
  cmd->callback([args] { run_refine(*args); });
}

}  // namespace fuzzyq::cli

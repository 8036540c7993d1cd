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
#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/memory.hpp"
#include "fuzzyq/refinement_study.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "problem_args.hpp"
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
  std::size_t eval_points = 101;
  std::size_t max_uniform_states = 0;
  double bound = 0.0;
  std::string variant = "serial";
  int threads = 0;
  std::filesystem::path out = "refine.json";
  std::filesystem::path csv;
  std::string max_memory;
};

std::string joined(const std::vector<std::size_t>& v) {
  return fmt::format("{}", fmt::join(v, "x"));
}

nlohmann::json reached(const Reached& r) {
  if (!r.reached) return nullptr;
  return {{"states", r.states}, {"seconds", r.seconds}};
}

void run_refine(const RefineArgs& args) {
  const int threads = usable_threads(args.threads, false);
  const auto thread_cap = raise_thread_cap(threads);
  check_output_file(args.out, "--out");
  if (!args.csv.empty()) check_output_file(args.csv, "--csv");
  const ProblemDefinition def = resolve_problem(args.problem);
  const std::size_t dims = def.problem.partition.dims();
  RefinementStudyOptions o;
  std::vector<std::size_t> start = parse_counts(args.start, "--start", 0, 3);
  if (start.size() == 1) start.assign(dims, start.front());
  o.refine.start = start;
  o.refine.target = args.target;
  o.refine.max_states = args.max_states;
  o.refine.mark = args.mark;
  o.refine.score = args.score == "mean" ? RefineScore::mean : RefineScore::max;
  o.refine.max_rounds = args.max_rounds;
  o.refine.bound = args.bound;
  o.refine.threads = threads;
  try {
    o.refine.variant = parse_variant(args.variant);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("--variant: {}", e.what()));
  }
  o.reference = args.reference;
  o.eval_points = args.eval_points;
  o.max_uniform_states = args.max_uniform_states;
  SolverOptions options = def.options;
  options.threads = threads;
  Problem finest = def.problem;
  try {
    finest = with_uniform_grid(def.problem, std::vector<std::size_t>(dims, o.reference));
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("--reference {}: {}", o.reference, e.what()));
  }
  const MemoryNeed need =
      solve_memory_need(finest, auto_layout(finest), {o.refine.variant}, options);
  check_memory(
      need.bytes,
      fmt::format("the reference on {} centres per dimension: {}", o.reference, need.detail),
      args.max_memory);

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
  std::vector<FileWriter> files{{args.out, [&](std::ostream& f) { f << doc.dump(2) << '\n'; }}};
  if (!args.csv.empty()) files.push_back({args.csv, [&](std::ostream& f) { f << csv.str(); }});
  write_files_atomically(files);
  for (const FileWriter& f : files) spdlog::info("wrote {}", f.first.string());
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
      ->capture_default_str();
  cmd->add_option("--eval-points", args->eval_points,
                  "Evaluation points per dimension (none on a centre)")
      ->capture_default_str();
  cmd->add_option("--max-uniform-states", args->max_uniform_states,
                  "The largest uniform grid compared (default 4 times the refined grid's states)");
  cmd->add_option("--bound", args->bound,
                  "Each solve's certified bound (default 1e-6 of max_abs_reward / (1 - gamma))");
  cmd->add_option("--variant", args->variant, "The variant that solves")->capture_default_str();
  cmd->add_option("--threads", args->threads, "oneTBB threads, 0 for all cores")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "JSON file to write")->capture_default_str();
  cmd->add_option("--csv", args->csv, "CSV file to write, one row per grid");
  cmd->add_option("--max-memory", args->max_memory,
                  "Refuse a reference estimated to need more than this (default: the memory "
                  "available)");
  cmd->callback([args] { run_refine(*args); });
}

}  // namespace fuzzyq::cli

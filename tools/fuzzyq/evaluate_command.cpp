// SPDX-License-Identifier: MIT
#include "evaluate_command.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "cli_parse.hpp"
#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/evaluation.hpp"
#include "fuzzyq/memory.hpp"
#include "fuzzyq/solver_options.hpp"
#include "fuzzyq/thread_count.hpp"
#include "policy_source.hpp"
#include "results_json.hpp"

namespace fuzzyq::cli {

namespace {

struct EvaluateArgs {
  PolicySourceArgs source;
  std::string starts_grid;  // empty: 5 per dimension
  std::vector<std::string> x0;
  std::string policy = "both";
  double epsilon = 0.01;
  std::optional<double> gamma;  // unset: the solution's, else the problem's
  int threads = 0;
  std::filesystem::path out = "evaluation.json";
  std::filesystem::path csv;
  std::string max_memory;           // empty: the memory available
  std::optional<std::size_t> runs;  // unset: 1, or kStochasticRuns for a model with disturbances
  std::uint64_t seed = 0;
};

// Runs per start of a model with disturbances when --runs is not given: enough for a standard
// error of about a fifth of the returns' spread.
constexpr std::size_t kStochasticRuns = 20;

nlohmann::json evaluation_json(const PolicyEvaluation& ev, double sample_time) {
  nlohmann::json starts = nlohmann::json::array();
  for (const StartOutcome& o : ev.starts) {
    nlohmann::json start = {
        {"x0", o.x0},
        {"return", o.discounted_return},
        {"steps", o.steps},
        {"terminated", o.terminated},
        {"reached_goal", ev.has_goal ? nlohmann::json(o.reached_goal) : nullptr},
        {"steps_to_goal", o.reached_goal ? nlohmann::json(o.steps_to_goal) : nullptr},
        {"time_to_goal", o.reached_goal ? nlohmann::json(o.steps_to_goal * sample_time) : nullptr}};
    if (ev.runs > 1) {
      start["runs"] = o.runs;
      start["return_standard_error"] = o.return_standard_error;
      start["goal_runs"] = ev.has_goal ? nlohmann::json(o.goal_runs) : nullptr;
      start["terminated_runs"] = o.terminated_runs;
    }
    starts.push_back(std::move(start));
  }
  return {{"horizon_steps", ev.horizon},
          {"summary",
           {{"mean_return", ev.mean_return},
            {"mean_return_standard_error", ev.mean_return_standard_error},
            {"min_return", ev.min_return},
            {"max_return", ev.max_return},
            {"has_goal", ev.has_goal},
            {"fraction_reaching_goal",
             ev.has_goal ? nlohmann::json(ev.fraction_reaching_goal) : nullptr},
            {"fraction_terminated", ev.fraction_terminated},
            {"starts", ev.starts.size()},
            {"runs_per_start", ev.runs}}},
          {"starts", starts}};
}

void run_evaluate(const EvaluateArgs& args) {
  const int threads = usable_threads(args.threads, false);
  const ThreadCap thread_cap(threads);
  if (!(args.epsilon > 0.0) || !std::isfinite(args.epsilon))
    throw UsageError(fmt::format("--epsilon {} must be a positive number", args.epsilon));
  if (args.threads < 0 || args.threads > kMaxThreads) {
    throw UsageError(
        fmt::format("--threads {} is outside 0 to {} (0: all cores)", args.threads, kMaxThreads));
  }
  if (args.policy != "both" && args.policy != "crisp" && args.policy != "interpolated") {
    throw UsageError(
        fmt::format("--policy '{}' is not one of crisp, interpolated, both", args.policy));
  }
  // Before any work: the outputs can be written, and are not the same file.
  check_output_files(args.out, args.csv);
  const PolicySource source = load_policy_source(args.source);
  const Problem& problem = source.definition.problem;
  const double gamma = args.gamma.value_or(source.definition.options.gamma);
  if (!(gamma >= 0.0 && gamma < 1.0))
    throw UsageError(fmt::format("--gamma {} is outside [0, 1)", gamma));
  try {
    (void)horizon_for_precision(args.epsilon, gamma, problem.model->max_abs_reward());
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("--epsilon/--gamma: {}", e.what()));
  }

  const std::vector<std::string> kinds = args.policy == "both"
                                             ? std::vector<std::string>{"crisp", "interpolated"}
                                             : std::vector<std::string>{args.policy};
  const std::size_t d = problem.model->state_dim();
  const bool stochastic = !problem.model->noise().empty();
  if (args.runs && *args.runs == 0) throw UsageError("--runs 0: a start needs at least one run");
  const std::size_t runs = stochastic ? args.runs.value_or(kStochasticRuns) : 1;
  if (!stochastic && args.runs && *args.runs > 1) {
    spdlog::warn(
        "--runs {}: model '{}' has no disturbances, so every run of a start is the same; "
        "one run a start",
        *args.runs, problem.name);
  }
  std::vector<std::vector<double>> starts;
  for (const std::string& text : args.x0) starts.push_back(parse_state(text, "--x0", problem));
  if (starts.empty()) {
    const std::vector<std::size_t> counts =
        args.starts_grid.empty() ? std::vector<std::size_t>(d, 5)
                                 : parse_counts(args.starts_grid, "--starts-grid", d, 1);
    // The grid's size, saturating: refused below for memory before it is built.
    std::size_t total = 1;
    for (std::size_t c : counts)
      total = total > std::numeric_limits<std::size_t>::max() / c
                  ? std::numeric_limits<std::size_t>::max()
                  : total * c;
    const MemoryNeed need =
        evaluation_memory_need(total > std::numeric_limits<std::size_t>::max() / runs
                                   ? std::numeric_limits<std::size_t>::max()
                                   : total * runs,
                               d, kinds.size());
    check_memory(need.bytes, need.detail, args.max_memory);
    starts = grid_of_starts(problem.model->state_bounds(), counts);
  }

  nlohmann::json doc = problem_json(problem);
  doc["gamma"] = gamma;
  doc["epsilon"] = args.epsilon;
  // A model with disturbances: the runs per start and the seed they were drawn with.
  doc["runs_per_start"] = runs;
  doc["seed"] = stochastic ? nlohmann::json(args.seed) : nullptr;
  doc["policies"] = nlohmann::json::object();
  std::ostringstream csv;
  csv << fmt::format("policy,start,{},return,terminated,reached_goal,time_to_goal\n",
                     fmt::join(problem.model->state_names(), ","));
  fmt::print("{:<14}{:>10}{:>14}{:>14}{:>14}{:>16}\n", "policy", "starts", "mean return",
             "min return", "max return", "reach the goal");
  for (const std::string& kind : kinds) {
    const auto policy = make_policy(kind, problem, source.theta);
    const PolicyEvaluation ev = evaluate_policy(*problem.model, *policy, starts,
                                                {gamma, args.epsilon, threads, runs, args.seed});
    doc["policies"][kind] = evaluation_json(ev, problem.model->sample_time());
    fmt::print("{:<14}{:>10}{:>14.4f}{:>14.4f}{:>14.4f}{:>16}\n", kind, ev.starts.size(),
               ev.mean_return, ev.min_return, ev.max_return,
               ev.has_goal ? fmt::format("{:.1f}%", 100.0 * ev.fraction_reaching_goal)
                           : std::string("no goal set"));
    for (std::size_t s = 0; s < ev.starts.size(); ++s) {
      const StartOutcome& o = ev.starts[s];
      csv << fmt::format(
          "{},{},{:.17g},{:.17g},{},{},{}\n", kind, s, fmt::join(o.x0, ","), o.discounted_return,
          o.terminated ? 1 : 0, ev.has_goal ? (o.reached_goal ? "1" : "0") : "",
          o.reached_goal ? fmt::format("{:.10g}", o.steps_to_goal * problem.model->sample_time())
                         : std::string());
    }
    spdlog::info("{}: horizon {} steps for precision {}", kind, ev.horizon, args.epsilon);
    if (stochastic) {
      spdlog::info("{}: {} runs a start (seed {}), mean return {:.6g} +- {:.3g} (standard error)",
                   kind, runs, args.seed, ev.mean_return, ev.mean_return_standard_error);
    }
  }
  // Both files, or neither: each is written whole before either replaces an old one.
  std::vector<FileWriter> files{{args.out, [&](std::ostream& o) { o << doc.dump(2) << '\n'; }}};
  if (!args.csv.empty()) files.push_back({args.csv, [&](std::ostream& o) { o << csv.str(); }});
  write_files_atomically(files);
  for (const FileWriter& f : files) spdlog::info("wrote {}", f.first.string());
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand("evaluate", "Evaluate the crisp and interpolated policies");
  add_policy_source_options(*cmd, args->source);
  cmd->add_option("--starts-grid", args->starts_grid,
                  "Starts evenly spaced over the state bounds, a count per dimension (1: the "
                  "middle; default 5 each)")
      ->check(non_empty("--starts-grid"));
  cmd->add_option("--x0", args->x0,
                  "Explicit starts instead of the grid, components comma-separated in the "
                  "problem's order");
  cmd->add_option("--policy", args->policy, "crisp, interpolated or both")->capture_default_str();
  cmd->add_option("--epsilon", args->epsilon, "Precision of each discounted return")
      ->capture_default_str();
  cmd->add_option("--gamma", args->gamma,
                  "Discount factor (default: the solution's, else the problem's)");
  cmd->add_option("--threads", args->threads, "oneTBB threads, 0 for all cores")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "JSON file to write")->capture_default_str();
  cmd->add_option("--csv", args->csv, "CSV file to write, one row per policy and start");
  cmd->add_option("--max-memory", args->max_memory,
                  "Refuse a start grid whose outcomes need more than this (8G, 512M; default: the "
                  "memory available)");
  cmd->add_option("--runs", args->runs,
                  fmt::format("Runs per start of a model with disturbances, each drawing them "
                              "from their distributions (default {}; a deterministic model runs "
                              "once)",
                              kStochasticRuns));
  cmd->add_option("--seed", args->seed,
                  "Seed of the disturbances' draws: the same seed, the same numbers")
      ->capture_default_str();
  cmd->callback([args] { run_evaluate(*args); });
}

}  // namespace fuzzyq::cli

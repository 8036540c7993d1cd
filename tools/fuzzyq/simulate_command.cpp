// SPDX-License-Identifier: MIT
#include "simulate_command.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include "cli_parse.hpp"
#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/policy.hpp"
#include "fuzzyq/simulation.hpp"
#include "policy_source.hpp"

namespace fuzzyq::cli {

namespace {

struct SimulateArgs {
  PolicySourceArgs source;
  std::vector<std::string> x0;
  std::string policy = "interpolated";
  double seconds = 15.0;
  std::optional<double> gamma;  // unset: the solution's, else the problem's
  std::filesystem::path out;    // empty: stdout
  std::size_t runs = 1;         // per start, for a model with disturbances
  std::uint64_t seed = 0;
};

void write_csv(std::ostream& out, const Problem& problem, const std::vector<Trajectory>& runs) {
  const auto sn = problem.model->state_names();
  const auto an = problem.model->action_names();
  out << fmt::format("run,step,time,{},{},reward\n", fmt::join(sn, ","), fmt::join(an, ","));
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Trajectory& t = runs[k];
    const auto state = [&](std::size_t s) {
      return std::span<const double>(t.states.data() + s * t.state_dim, t.state_dim);
    };
    for (std::size_t s = 0; s < t.steps(); ++s) {
      out << fmt::format(
          "{},{},{:.10g},{:.17g},{:.17g},{:.17g}\n", k, s, s * t.sample_time,
          fmt::join(state(s), ","),
          fmt::join(std::span<const double>(t.actions.data() + s * t.action_dim, t.action_dim),
                    ","),
          t.rewards[s]);
    }
    // The final state has no action or reward of its own: those cells stay empty.
    out << fmt::format("{},{},{:.10g},{:.17g},{}\n", k, t.steps(), t.steps() * t.sample_time,
                       fmt::join(state(t.steps()), ","), std::string(t.action_dim, ','));
  }
}

void run_simulate(const SimulateArgs& args) {
  if (args.gamma && !(*args.gamma >= 0.0 && *args.gamma < 1.0)) {
    throw UsageError(fmt::format("--gamma {} is outside [0, 1)", *args.gamma));
  }
  if (!(args.seconds > 0.0) || !std::isfinite(args.seconds)) {
    throw UsageError(fmt::format("--seconds {} must be a positive number", args.seconds));
  }
  const PolicySource source = load_policy_source(args.source);
  const Problem& problem = source.definition.problem;
  const double gamma = args.gamma.value_or(source.definition.options.gamma);
  std::vector<std::vector<double>> starts;
  for (const std::string& text : args.x0) {
    starts.push_back(parse_state(text, "--x0", problem));
  }
  const std::unique_ptr<Policy> policy = make_policy(args.policy, problem, source.theta);
  // A trajectory is kept whole (and written to the CSV): checked here, in seconds, before the
  // library's own check in steps.
  const double step_count = args.seconds / problem.model->sample_time();
  if (!(step_count <= static_cast<double>(kMaxSimulationSteps))) {
    throw UsageError(fmt::format("--seconds {} is {:.3g} steps of {} s; at most {} are simulated",
                                 args.seconds, step_count, problem.model->sample_time(),
                                 kMaxSimulationSteps));
  }
  const auto steps = static_cast<std::size_t>(std::llround(step_count));

  if (args.runs == 0) throw UsageError("--runs 0: a start needs at least one run");
  const bool stochastic = !problem.model->noise().empty();
  if (!stochastic && args.runs > 1) {
    spdlog::warn(
        "--runs {}: model '{}' has no disturbances, so every run of a start is the same; "
        "one run a start",
        args.runs, problem.name);
  }
  const std::size_t per_start = stochastic ? args.runs : 1;
  // Run k of start s draws its disturbances with run_seed(seed, s * runs + k), as evaluate does.
  std::vector<Trajectory> runs;
  for (std::size_t s = 0; s < starts.size(); ++s) {
    double sum = 0.0, sum_sq = 0.0;
    for (std::size_t k = 0; k < per_start; ++k) {
      runs.push_back(simulate(*problem.model, *policy, starts[s], steps, gamma, {},
                              run_seed(args.seed, s * per_start + k)));
      sum += runs.back().discounted_return;
      sum_sq += runs.back().discounted_return * runs.back().discounted_return;
    }
    const auto n = static_cast<double>(per_start);
    if (per_start == 1) {
      spdlog::info("start [{}]: {} steps, discounted return {:.6g}", fmt::join(starts[s], ", "),
                   runs.back().steps(), runs.back().discounted_return);
    } else {
      const double se = std::sqrt(std::max(0.0, (sum_sq - sum * sum / n) / (n - 1.0)) / n);
      spdlog::info(
          "start [{}]: {} runs (seed {}), discounted return {:.6g} +- {:.3g} (standard "
          "error)",
          fmt::join(starts[s], ", "), per_start, args.seed, sum / n, se);
    }
  }
  if (args.out.empty()) {
    write_csv(std::cout, problem, runs);
  } else {
    write_file_atomically(args.out, [&](std::ostream& out) { write_csv(out, problem, runs); });
    spdlog::info("wrote {}", args.out.string());
  }
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Run a solved policy on the true dynamics");
  add_policy_source_options(*cmd, args->source);
  cmd->add_option("--x0", args->x0,
                  "Initial state, its components comma-separated in the problem's order (repeat "
                  "for several; --x0=-1,0 when the first is negative)")
      ->required();
  cmd->add_option("--policy", args->policy, "crisp or interpolated")->capture_default_str();
  cmd->add_option("--seconds", args->seconds, "Simulated time")->capture_default_str();
  cmd->add_option("--gamma", args->gamma,
                  "Discount factor of the reported returns (default: the solution's or the "
                  "problem's)");
  cmd->add_option("--out", args->out, "CSV file to write (default: standard output)");
  cmd->add_option("--runs", args->runs,
                  "Runs per start of a model with disturbances, each drawing them from their "
                  "distributions (numbered in the CSV's run column, start by start)")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed,
                  "Seed of the disturbances' draws: the same seed, the same runs")
      ->capture_default_str();
  cmd->callback([args] { run_simulate(*args); });
}

}  // namespace fuzzyq::cli

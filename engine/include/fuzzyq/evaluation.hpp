// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "fuzzyq/model.hpp"
#include "fuzzyq/policy.hpp"

namespace fuzzyq {

// The smallest horizon K whose truncated discounted return is within epsilon of the infinite one
// for any policy: the tail sum_{k >= K} gamma^k |rho| <= gamma^K max|rho| / (1 - gamma) <= epsilon,
// that is K = ceil(log(epsilon (1 - gamma) / max|rho|) / log gamma), at least 1.
[[nodiscard]] std::size_t horizon_for_precision(double epsilon, double gamma,
                                                double max_abs_reward);

struct EvaluationOptions {
  double gamma = 0.98;
  double epsilon = 0.01;  // precision of each return; sets the horizon
  int threads = 0;        // 0: all cores
  // A model with disturbances (Model::noise) is run `runs` times from each start, run k of start s
  // drawing them from their distributions with the seed run_seed(seed, s * runs + k)
  // (fuzzyq/simulation.hpp): the same seed gives the same numbers on any thread count. A
  // deterministic model is run once whatever `runs` says.
  std::size_t runs = 1;
  std::uint64_t seed = 0;
};

// One start: its return and whether (and after how many steps) the model's goal set was reached
// (Model::in_goal; never, for a model without one). Over several runs (a stochastic model's): the
// mean return and its standard error, the goal reached and the run terminated when every run did
// (goal_runs and terminated_runs count them), the slowest run's steps to the goal and the longest
// run's steps.
struct StartOutcome {
  std::vector<double> x0;
  double discounted_return = 0.0;
  bool reached_goal = false;
  std::size_t steps_to_goal = 0;  // the first k with x_k in the goal set
  bool terminated = false;        // the run ended in a terminal state before the horizon
  std::size_t steps = 0;          // steps simulated
  std::size_t runs = 1;
  double return_standard_error = 0.0;  // 0 for one run
  std::size_t goal_runs = 0;
  std::size_t terminated_runs = 0;
};

struct PolicyEvaluation {
  std::size_t horizon = 0;
  std::size_t runs = 1;  // per start
  std::vector<StartOutcome> starts;
  // Over every run of every start; min and max over the starts' means. The standard error is the
  // mean's over the disturbances, the starts being given: sqrt(sum of the starts' squared
  // standard errors) / starts (0 for one run a start).
  double mean_return = 0.0;
  double mean_return_standard_error = 0.0;
  double min_return = 0.0;
  double max_return = 0.0;
  bool has_goal = false;                // the model has a goal set; the fraction below means it
  double fraction_reaching_goal = 0.0;  // of the runs; 0 when it has none
  double fraction_terminated = 0.0;     // of the runs
};

// Simulates `policy` on `model` from every start for the horizon the precision asks for. Starts
// run in parallel, each on its own, so the result does not depend on the thread count. For a
// model of expensive calls (Model::batch_size() above its default, one written in Python) the
// runs advance in lockstep instead, one step_batch over the runs still going per step: the same
// numbers, with horizon calls of the model instead of horizon x starts. `stop_requested`, when
// given, is asked before each start's run and every 1,024 steps of it (at every step of the runs
// in lockstep): fuzzyq::Cancelled once it holds (Ctrl-C in Python).
[[nodiscard]] PolicyEvaluation evaluate_policy(const Model& model, const Policy& policy,
                                               const std::vector<std::vector<double>>& starts,
                                               const EvaluationOptions& options,
                                               const std::function<bool()>& stop_requested = {});

// counts[k] evenly spaced values over the model's bounds in each dimension (a count of 1 takes the
// middle), all combinations, the last dimension fastest.
[[nodiscard]] std::vector<std::vector<double>> grid_of_starts(
    const Box& bounds, const std::vector<std::size_t>& counts);

}  // namespace fuzzyq

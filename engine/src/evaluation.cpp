// SPDX-License-Identifier: MIT
#include "fuzzyq/evaluation.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/simulation.hpp"
#include "thread_arena.hpp"

namespace fuzzyq {

std::size_t horizon_for_precision(double epsilon, double gamma, double max_abs_reward) {
  if (!(epsilon > 0.0))
    throw std::invalid_argument(fmt::format("epsilon = {} must be positive", epsilon));
  if (!(gamma >= 0.0 && gamma < 1.0)) {
    throw std::invalid_argument(fmt::format("gamma = {} is outside [0, 1)", gamma));
  }
  if (gamma == 0.0 || max_abs_reward <= 0.0) return 1;
  const double k = std::log(epsilon * (1.0 - gamma) / max_abs_reward) / std::log(gamma);
  // Every start simulates this many steps: beyond 10^7 an evaluation of a grid of starts takes
  // hours, and a trajectory's states no longer fit in memory comfortably.
  constexpr double kMaxHorizon = 1e7;
  if (!(k <= kMaxHorizon)) {
    throw std::invalid_argument(fmt::format(
        "epsilon = {} and gamma = {} need a horizon of {:.3g} steps, more than the {:.0e} an "
        "evaluation simulates (raise epsilon or lower gamma)",
        epsilon, gamma, k, kMaxHorizon));
  }
  return static_cast<std::size_t>(std::max(1.0, std::ceil(k)));
}

namespace {

// The horizon is exact only while |reward| stays within the model's declared bound: a run that
// leaves it makes the evaluation's precision a false claim, so it is refused with the step named.
void check_rewards(const Model& model, const Trajectory& t, std::size_t horizon) {
  const double bound = model.max_abs_reward();
  for (std::size_t k = 0; k < t.steps(); ++k) {
    if (!(std::abs(t.rewards[k]) <= bound * (1.0 + 1e-12))) {
      const std::size_t d = t.state_dim;
      std::vector<double> x(t.states.begin() + static_cast<long>(k * d),
                            t.states.begin() + static_cast<long>((k + 1) * d));
      throw InputError(fmt::format(
          "model '{}' declares max_abs_reward = {}, but its reward is {} at step {} of the run "
          "from [{}] (state [{}]): the evaluation's horizon of {} steps rests on that bound; "
          "declare at least {}",
          model.name(), bound, t.rewards[k], k,
          fmt::join(t.states.begin(), t.states.begin() + static_cast<long>(d), ", "),
          fmt::join(x, ", "), horizon, std::abs(t.rewards[k])));
    }
  }
}

}  // namespace

PolicyEvaluation evaluate_policy(const Model& model, const Policy& policy,
                                 const std::vector<std::vector<double>>& starts,
                                 const EvaluationOptions& options) {
  PolicyEvaluation ev;
  ev.has_goal = model.has_goal();
  ev.horizon = horizon_for_precision(options.epsilon, options.gamma, model.max_abs_reward());
  ev.starts.resize(starts.size());
  detail::run_with_threads(options.threads, [&] {
    tbb::parallel_for(std::size_t{0}, starts.size(), [&](std::size_t s) {
      const Trajectory t = simulate(model, policy, starts[s], ev.horizon, options.gamma);
      check_rewards(model, t, ev.horizon);
      StartOutcome& out = ev.starts[s];
      out.x0 = starts[s];
      out.discounted_return = t.discounted_return;
      out.terminated = t.terminated;
      out.steps = t.steps();
      if (model.has_goal()) {
        const std::size_t d = t.state_dim;
        for (std::size_t k = 0; k <= t.steps(); ++k) {
          if (model.in_goal(std::span<const double>(t.states.data() + k * d, d))) {
            out.reached_goal = true;
            out.steps_to_goal = k;
            break;
          }
        }
      }
    });
  });
  if (!starts.empty()) {
    double sum = 0.0;
    std::size_t reached = 0, terminated = 0;
    ev.min_return = ev.max_return = ev.starts[0].discounted_return;
    for (const StartOutcome& o : ev.starts) {  // in start order: the same sum on any thread count
      sum += o.discounted_return;
      ev.min_return = std::min(ev.min_return, o.discounted_return);
      ev.max_return = std::max(ev.max_return, o.discounted_return);
      reached += o.reached_goal ? 1 : 0;
      terminated += o.terminated ? 1 : 0;
    }
    const auto n = static_cast<double>(starts.size());
    ev.mean_return = sum / n;
    ev.fraction_reaching_goal = static_cast<double>(reached) / n;
    ev.fraction_terminated = static_cast<double>(terminated) / n;
  }
  return ev;
}

std::vector<std::vector<double>> grid_of_starts(const Box& bounds,
                                                const std::vector<std::size_t>& counts) {
  if (counts.size() != bounds.lower.size()) {
    throw std::invalid_argument(fmt::format("the start grid has {} counts for {} dimensions",
                                            counts.size(), bounds.lower.size()));
  }
  std::vector<std::vector<double>> axes(counts.size());
  std::size_t total = 1;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    if (counts[k] == 0) throw std::invalid_argument(fmt::format("start grid count {} is 0", k));
    for (std::size_t i = 0; i < counts[k]; ++i) {
      const double t =
          counts[k] == 1 ? 0.5 : static_cast<double>(i) / static_cast<double>(counts[k] - 1);
      axes[k].push_back(bounds.lower[k] * (1.0 - t) + bounds.upper[k] * t);
    }
    total *= counts[k];
  }
  std::vector<std::vector<double>> starts(total, std::vector<double>(counts.size()));
  for (std::size_t s = 0; s < total; ++s) {
    std::size_t rest = s;
    for (std::size_t k = counts.size(); k-- > 0;) {
      starts[s][k] = axes[k][rest % counts[k]];
      rest /= counts[k];
    }
  }
  return starts;
}

}  // namespace fuzzyq

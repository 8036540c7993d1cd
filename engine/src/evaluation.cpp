// SPDX-License-Identifier: MIT
#include "fuzzyq/evaluation.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/simulation.hpp"
#include "thread_arena.hpp"

namespace fuzzyq {

std::size_t horizon_for_precision(double epsilon, double gamma, double max_abs_reward) {
  // A non-finite precision would give a one-step horizon and report every return as exact.
  if (!(epsilon > 0.0) || !std::isfinite(epsilon))
    throw std::invalid_argument(fmt::format("epsilon = {} must be a positive number", epsilon));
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
void check_reward(const Model& model, std::span<const double> x0, std::span<const double> x,
                  std::size_t k, double reward, std::size_t horizon) {
  const double bound = model.max_abs_reward();
  if (std::abs(reward) <= bound * (1.0 + 1e-12)) return;
  throw InputError(fmt::format(
      "model '{}' declares max_abs_reward = {}, but its reward is {} at step {} of the run from "
      "[{}] (state [{}]): the evaluation's horizon of {} steps rests on that bound; declare at "
      "least {}",
      model.name(), bound, reward, k, fmt::join(x0, ", "), fmt::join(x, ", "), horizon,
      std::abs(reward)));
}

void check_rewards(const Model& model, const Trajectory& t, std::size_t horizon) {
  const std::size_t d = t.state_dim;
  for (std::size_t k = 0; k < t.steps(); ++k) {
    check_reward(model, std::span<const double>(t.states.data(), d),
                 std::span<const double>(t.states.data() + k * d, d), k, t.rewards[k], horizon);
  }
}

// Each run on its own (simulate), the runs in parallel: for a model of cheap calls. Run s starts
// from starts[s] and draws its disturbances with seeds[s]; its outcome goes to out[s].
void evaluate_each(const Model& model, const Policy& policy,
                   const std::vector<std::vector<double>>& starts,
                   const std::vector<std::uint64_t>& seeds, const EvaluationOptions& options,
                   const std::function<bool()>& stop, std::size_t horizon,
                   std::vector<StartOutcome>& outcomes) {
  detail::run_with_threads(options.threads, [&] {
    tbb::parallel_for(std::size_t{0}, starts.size(), [&](std::size_t s) {
      if (stop && stop()) throw Cancelled("the evaluation was asked to stop");
      const Trajectory t =
          simulate(model, policy, starts[s], horizon, options.gamma, stop, seeds[s]);
      check_rewards(model, t, horizon);
      StartOutcome& out = outcomes[s];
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
}

// Every start's run advanced in lockstep, one step_batch per block of the runs still going: for a
// model whose cost is per call (Model::batch_size() above the per-sample default), which is then
// called about horizon times instead of horizon x starts times. Each run's numbers are the ones
// evaluate_each gives it: the same operations in the same order.
void evaluate_in_lockstep(const Model& model, const Policy& policy,
                          const std::vector<std::vector<double>>& starts,
                          const std::vector<std::uint64_t>& seeds, const EvaluationOptions& options,
                          const std::function<bool()>& stop, std::size_t horizon,
                          std::vector<StartOutcome>& outcomes) {
  const std::size_t n = starts.size(), d = model.state_dim(), du = model.action_dim();
  const std::size_t batch = std::max<std::size_t>(1, model.batch_size());
  const bool has_goal = model.has_goal();
  const std::vector<Noise> noise = model.noise();
  const std::size_t dw = noise.size();
  std::vector<double> x(n * d), xs(n * d), us(n * du), next(n * d), reward(n), discount(n, 1.0);
  std::vector<double> ws(n * dw);
  std::vector<std::uint8_t> terminal(n);
  std::vector<std::size_t> live(n);
  std::vector<std::mt19937_64> random;
  for (std::size_t s = 0; s < n; ++s) {
    std::copy(starts[s].begin(), starts[s].end(), x.begin() + static_cast<long>(s * d));
    live[s] = s;
    outcomes[s].reached_goal =
        has_goal && model.in_goal(std::span<const double>(x.data() + s * d, d));
    if (dw > 0) random.emplace_back(seeds[s]);
  }
  for (std::size_t k = 0; k < horizon && !live.empty(); ++k) {
    if (stop && stop())
      throw Cancelled(fmt::format("the evaluation was asked to stop at step {}", k));
    const std::size_t m = live.size();
    detail::run_with_threads(options.threads, [&] {
      tbb::parallel_for(std::size_t{0}, m, [&](std::size_t j) {
        const std::span<const double> xi(x.data() + live[j] * d, d);
        std::copy(xi.begin(), xi.end(), xs.begin() + static_cast<long>(j * d));
        policy.act(xi, std::span<double>(us.data() + j * du, du));
      });
    });
    // Each run's disturbances from its own generator, as simulate draws them.
    for (std::size_t j = 0; j < m && dw > 0; ++j)
      draw_disturbances(noise, random[live[j]], std::span<double>(ws.data() + j * dw, dw));
    for (std::size_t b = 0; b < m; b += batch) {
      const std::size_t c = std::min(batch, m - b);
      model.step_batch_disturbed(std::span<const double>(xs.data() + b * d, c * d),
                                 std::span<const double>(us.data() + b * du, c * du),
                                 std::span<const double>(ws.data() + b * dw, c * dw),
                                 std::span<double>(next.data() + b * d, c * d),
                                 std::span<double>(reward.data() + b, c),
                                 std::span<std::uint8_t>(terminal.data() + b, c));
    }
    std::size_t still = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t s = live[j];
      StartOutcome& out = outcomes[s];
      const std::span<const double> xn(next.data() + j * d, d);
      check_reward(model, starts[s], std::span<const double>(xs.data() + j * d, d), k, reward[j],
                   horizon);
      out.discounted_return += discount[s] * reward[j];
      discount[s] *= options.gamma;
      out.steps = k + 1;
      std::copy(xn.begin(), xn.end(), x.begin() + static_cast<long>(s * d));
      if (has_goal && !out.reached_goal && model.in_goal(xn)) {
        out.reached_goal = true;
        out.steps_to_goal = k + 1;
      }
      if (terminal[j] != 0) {
        out.terminated = true;
      } else {
        live[still++] = s;
      }
    }
    live.resize(still);
  }
}

}  // namespace

PolicyEvaluation evaluate_policy(const Model& model, const Policy& policy,
                                 const std::vector<std::vector<double>>& starts,
                                 const EvaluationOptions& options,
                                 const std::function<bool()>& stop) {
  PolicyEvaluation ev;
  ev.has_goal = model.has_goal();
  ev.horizon = horizon_for_precision(options.epsilon, options.gamma, model.max_abs_reward());
  if (options.runs == 0) throw std::invalid_argument("runs = 0: a start needs at least one run");
  ev.runs = model.noise().empty() ? 1 : options.runs;
  const std::size_t runs = ev.runs, total = starts.size() * runs;
  // Every run of every start, run k of start s at s * runs + k, with its own seed.
  std::vector<std::vector<double>> run_starts;
  std::vector<std::uint64_t> seeds;
  run_starts.reserve(total);
  for (std::size_t i = 0; i < total; ++i) {
    run_starts.push_back(starts[i / runs]);
    seeds.push_back(run_seed(options.seed, i));
  }
  std::vector<StartOutcome> outcomes(total);
  // 64 is Model::batch_size()'s default, the mark of a model of per-sample calls.
  if (model.batch_size() > 64) {
    evaluate_in_lockstep(model, policy, run_starts, seeds, options, stop, ev.horizon, outcomes);
  } else {
    evaluate_each(model, policy, run_starts, seeds, options, stop, ev.horizon, outcomes);
  }
  // The runs of each start folded in run order, and the starts in start order: the same sums on
  // any thread count.
  ev.starts.resize(starts.size());
  double sum = 0.0;
  std::size_t reached = 0, terminated = 0;
  for (std::size_t s = 0; s < starts.size(); ++s) {
    StartOutcome& o = ev.starts[s];
    o.x0 = starts[s];
    o.runs = runs;
    o.reached_goal = true;
    o.terminated = true;
    double start_sum = 0.0, start_sq = 0.0;
    for (std::size_t k = 0; k < runs; ++k) {
      const StartOutcome& r = outcomes[s * runs + k];
      start_sum += r.discounted_return;
      start_sq += r.discounted_return * r.discounted_return;
      o.goal_runs += r.reached_goal ? 1 : 0;
      o.terminated_runs += r.terminated ? 1 : 0;
      o.reached_goal = o.reached_goal && r.reached_goal;
      o.terminated = o.terminated && r.terminated;
      o.steps = std::max(o.steps, r.steps);
      if (r.reached_goal) o.steps_to_goal = std::max(o.steps_to_goal, r.steps_to_goal);
    }
    const auto n = static_cast<double>(runs);
    o.discounted_return = start_sum / n;
    if (runs > 1) {
      const double var = std::max(0.0, (start_sq - start_sum * start_sum / n) / (n - 1.0));
      o.return_standard_error = std::sqrt(var / n);
    }
    if (!o.reached_goal) o.steps_to_goal = 0;
    sum += start_sum;
    reached += o.goal_runs;
    terminated += o.terminated_runs;
    ev.min_return = s == 0 ? o.discounted_return : std::min(ev.min_return, o.discounted_return);
    ev.max_return = s == 0 ? o.discounted_return : std::max(ev.max_return, o.discounted_return);
  }
  if (total > 0) {
    const auto n = static_cast<double>(total);
    ev.mean_return = sum / n;
    // The starts are given, not drawn: the mean's error is the runs', sqrt(sum_s se_s^2) / S.
    double se_sq = 0.0;
    for (const StartOutcome& o : ev.starts)
      se_sq += o.return_standard_error * o.return_standard_error;
    ev.mean_return_standard_error = std::sqrt(se_sq) / static_cast<double>(ev.starts.size());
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

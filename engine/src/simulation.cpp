// SPDX-License-Identifier: MIT
#include "fuzzyq/simulation.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/memory.hpp"

namespace fuzzyq {

std::uint64_t run_seed(std::uint64_t seed, std::uint64_t run) noexcept {
  // SplitMix64 of the pair: nearby seeds and runs give unrelated generators.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (run + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

void draw_disturbances(const std::vector<Noise>& noise, std::mt19937_64& random,
                       std::span<double> w) {
  for (std::size_t k = 0; k < noise.size(); ++k) w[k] = draw_noise(noise[k], random);
}

Trajectory simulate(const Model& model, const Policy& policy, std::span<const double> x0,
                    std::size_t steps, double gamma, const std::function<bool()>& stop_requested,
                    std::uint64_t seed) {
  const std::size_t d = model.state_dim();
  const std::size_t du = model.action_dim();
  if (steps > kMaxSimulationSteps) {
    throw std::invalid_argument(fmt::format(
        "steps = {}: at most {} steps are simulated in one trajectory (it is kept whole)", steps,
        kMaxSimulationSteps));
  }
  // Kept whole: states, actions and rewards, refused before the reserve when they would not fit.
  const std::size_t bytes = (steps + 1) * (d + du + 1) * sizeof(double);
  check_memory(
      bytes, fmt::format("a trajectory of {} steps: {} states, actions and rewards", steps, steps),
      std::nullopt, "");
  if (x0.size() != d) {
    throw std::invalid_argument(
        fmt::format("initial state has {} components but the model's state has {}", x0.size(), d));
  }
  Trajectory t;
  t.state_dim = d;
  t.action_dim = du;
  t.sample_time = model.sample_time();
  t.states.assign(x0.begin(), x0.end());
  t.states.reserve((steps + 1) * d);
  std::vector<double> x(x0.begin(), x0.end()), u(du), next(d);
  const std::vector<Noise> noise = model.noise();
  std::vector<double> w(noise.size());
  std::mt19937_64 random(seed);
  double discount = 1.0;
  for (std::size_t k = 0; k < steps; ++k) {
    if (stop_requested && k % 1024 == 0 && stop_requested()) {
      throw Cancelled(
          fmt::format("the run from [{}] was asked to stop at step {}", fmt::join(x0, ", "), k));
    }
    policy.act(x, u);
    StepOutcome out;
    if (noise.empty()) {
      out = model.step(x, u, next);
    } else {
      draw_disturbances(noise, random, w);
      out = model.step_disturbed(x, u, w, next);
    }
    t.actions.insert(t.actions.end(), u.begin(), u.end());
    t.rewards.push_back(out.reward);
    t.states.insert(t.states.end(), next.begin(), next.end());
    t.discounted_return += discount * out.reward;
    discount *= gamma;
    x.swap(next);
    if (out.terminal) {
      t.terminated = true;
      break;
    }
  }
  return t;
}

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <vector>

#include "fuzzyq/model.hpp"
#include "fuzzyq/policy.hpp"

namespace fuzzyq {

// A closed-loop run: states x_0 .. x_K, actions u_0 .. u_{K-1}, rewards r_1 .. r_K, flat and
// row-major. It stops early when the model reports a terminal state.
struct Trajectory {
  std::size_t state_dim = 0;
  std::size_t action_dim = 0;
  double sample_time = 1.0;
  std::vector<double> states;      // (steps + 1) x state_dim
  std::vector<double> actions;     // steps x action_dim
  std::vector<double> rewards;     // steps
  double discounted_return = 0.0;  // sum_k gamma^k r_{k+1}, eq. (1)
  bool terminated = false;

  [[nodiscard]] std::size_t steps() const noexcept { return rewards.size(); }
};

// The most steps one trajectory may ask for: it is kept whole (states, actions, rewards), and
// 10^7 steps of a 4-D model are about 0.7 GB of it (a gigabyte of text in the command line's CSV).
inline constexpr std::size_t kMaxSimulationSteps = 10000000;

// Runs `policy` on the true dynamics of `model` from x0 for at most `steps` steps (at most
// kMaxSimulationSteps: std::invalid_argument naming the count before anything is allocated).
// `stop_requested`, when given, is asked every 1,024 steps: fuzzyq::Cancelled once it holds.
// A model with disturbances (Model::noise) has them drawn at every step from their distributions
// (not the solver's quadrature nodes) by a generator seeded with `seed`: the same seed, the same
// run, on any machine whose standard library draws as this one's (docs/DESIGN.md).
[[nodiscard]] Trajectory simulate(const Model& model, const Policy& policy,
                                  std::span<const double> x0, std::size_t steps, double gamma,
                                  const std::function<bool()>& stop_requested = {},
                                  std::uint64_t seed = 0);

// The seed of run `run` of a set seeded with `seed` (evaluation's runs per start, the command
// line's): each run's disturbances are its own, whatever order or thread runs it.
[[nodiscard]] std::uint64_t run_seed(std::uint64_t seed, std::uint64_t run) noexcept;

// Draws one value of each disturbance of `noise` into w (noise.size() values).
void draw_disturbances(const std::vector<Noise>& noise, std::mt19937_64& random,
                       std::span<double> w);

}  // namespace fuzzyq

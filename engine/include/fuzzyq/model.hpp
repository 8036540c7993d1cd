// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace fuzzyq {

// What one step of a model returns besides the next state.
struct StepOutcome {
  double reward = 0.0;    // rho(x, u), on the state the action is taken in
  bool terminal = false;  // the next state ends the episode: no value follows it
};

// An axis-aligned box: the state bounds a model declares.
struct Box {
  std::vector<double> lower;
  std::vector<double> upper;
};

// A deterministic control problem in discrete time: x_{k+1} = f(x_k, u_k), r_{k+1} = rho(x_k, u_k).
//
// An abstract class rather than a concept: problems are chosen at run time (by name on the command
// line, later from a TOML file), the engine and its compiled library are not templates, and one
// virtual call per step is nothing next to integrating an ODE (docs/DESIGN.md).
//
// step() is called concurrently from many threads on one const model, so it must not touch shared
// mutable state.
class Model {
 public:
  virtual ~Model() = default;

  [[nodiscard]] virtual std::size_t state_dim() const = 0;
  [[nodiscard]] virtual std::size_t action_dim() const = 0;
  [[nodiscard]] virtual Box state_bounds() const = 0;
  // Seconds between decisions (Ts); 1 for a model that is discrete-time by nature.
  [[nodiscard]] virtual double sample_time() const = 0;
  // Names for the state and action components, used in output files; x0, x1, ... and u0, u1, ...
  // unless a model says better.
  [[nodiscard]] virtual std::vector<std::string> state_names() const;
  [[nodiscard]] virtual std::vector<std::string> action_names() const;
  // The model's parameters by name, recorded in saved solutions so that a solution is refused by a
  // model that has changed since; none unless a model says.
  [[nodiscard]] virtual std::vector<std::pair<std::string, double>> parameters() const {
    return {};
  }
  // A bound on |rho(x, u)|, from which policy evaluation chooses its horizon.
  [[nodiscard]] virtual double max_abs_reward() const = 0;

  // Writes f(x, u) into next (size state_dim()) and returns rho(x, u) and whether f(x, u) is
  // terminal.
  virtual StepOutcome step(std::span<const double> x, std::span<const double> u,
                           std::span<double> next) const = 0;
};

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "fuzzyq/noise.hpp"

namespace fuzzyq {

// What one step of a model returns besides the next state.
struct StepOutcome {
  double reward = 0.0;    // rho(x, u) of the transition (the model decides on which state)
  bool terminal = false;  // the next state ends the episode: no value follows it
};

// An axis-aligned box: the state bounds a model declares.
struct Box {
  std::vector<double> lower;
  std::vector<double> upper;
};

// How `fuzzyq plot` draws a model's policy: a slice through two state dimensions with the others
// held at `slice`, trajectories from `starts` in the same plane, and optionally a background
// field (the model's background()) under both.
struct Drawing {
  std::size_t x_axis = 0;
  std::size_t y_axis = 1;
  std::vector<double> slice;                // a full state; empty: the middle of the bounds
  std::vector<std::vector<double>> starts;  // trajectory starts; empty: the slice's corners
  double seconds = 0.0;                     // trajectory length; 0: 100 sample times
  std::string background_label;             // empty: no background field
  // The actions are a vector in the drawing's plane (the navigation's accelerations in x and y):
  // drawn as arrows there. Otherwise each action component is drawn as a map of its own.
  bool actions_as_arrows = false;
};

// A control problem in discrete time: x_{k+1} = f(x_k, u_k), with a reward and a terminal flag per
// transition; or, for a model that declares disturbances (noise()), x_{k+1} = f(x_k, u_k, w_k)
// with w_k drawn independently at each step from their distributions.
//
// An abstract class rather than a concept: problems are chosen at run time (by name on the command
// line, or from a problem file), the engine and its compiled library are not templates, and one
// virtual call per step is nothing next to integrating an ODE (docs/DESIGN.md).
//
// step() is called concurrently from many threads on one const model, so it must not touch shared
// mutable state.
class Model {
 public:
  virtual ~Model() = default;

  // The model's name, recorded with its parameters in saved solutions and tables: a solution is
  // loaded only by a model of the same name and parameters.
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual std::size_t state_dim() const = 0;
  [[nodiscard]] virtual std::size_t action_dim() const = 0;
  [[nodiscard]] virtual Box state_bounds() const = 0;
  // Seconds between decisions (Ts); 1 for a model that is discrete-time by nature.
  [[nodiscard]] virtual double sample_time() const = 0;
  // Names and units of the state and action components, for output files and figures; x0, x1, ...
  // and u0, u1, ... and no units unless a model says better.
  [[nodiscard]] virtual std::vector<std::string> state_names() const;
  [[nodiscard]] virtual std::vector<std::string> action_names() const;
  [[nodiscard]] virtual std::vector<std::string> state_units() const;
  [[nodiscard]] virtual std::vector<std::string> action_units() const;
  // The model's parameters by name, recorded in saved solutions so that a solution is refused by a
  // model that has changed since; none unless a model says.
  [[nodiscard]] virtual std::vector<std::pair<std::string, double>> parameters() const {
    return {};
  }
  // For a model that numbers alone do not describe (dynamics given as expressions), the text that
  // does; recorded and compared like the parameters. Empty otherwise.
  [[nodiscard]] virtual std::string definition() const { return {}; }
  // A bound on |rho|, from which policy evaluation chooses its horizon.
  [[nodiscard]] virtual double max_abs_reward() const = 0;

  // Writes f(x, u) into next (size state_dim()) and returns the reward and whether f(x, u) is
  // terminal.
  virtual StepOutcome step(std::span<const double> x, std::span<const double> u,
                           std::span<double> next) const = 0;

  // The model's disturbances w, in the order step_disturbed takes them: none unless a model says.
  // A model that declares some overrides step_disturbed (and may override step_batch_disturbed);
  // its step() is then the nominal model (each w at its mean), and the compiler samples every
  // (center, action) at the nodes of their product rule (fuzzyq/noise.hpp).
  [[nodiscard]] virtual std::vector<Noise> noise() const { return {}; }
  // f(x, u, w) for one sample w (noise().size() values). The default is step(x, u, next) for a
  // model without disturbances, and std::logic_error for one that declares them without saying
  // how they act.
  virtual StepOutcome step_disturbed(std::span<const double> x, std::span<const double> u,
                                     std::span<const double> w, std::span<double> next) const;

  // n = reward.size() steps at once: row i of x (n x state_dim(), row-major), of u (n x
  // action_dim()) and of next, reward[i] and terminal[i] (1 or 0) are step()'s for that row. The
  // compiler calls this once per block of at most batch_size() rows. The default calls step() row
  // by row; a model whose cost is per call rather than per sample (one written over arrays in an
  // interpreted language) overrides both, and may then be called from several threads at once as
  // step() is.
  virtual void step_batch(std::span<const double> x, std::span<const double> u,
                          std::span<double> next, std::span<double> reward,
                          std::span<std::uint8_t> terminal) const;
  // The same with row i of w (n x noise().size()) as the disturbance of row i; the default calls
  // step_disturbed row by row, or step_batch for a model without disturbances.
  virtual void step_batch_disturbed(std::span<const double> x, std::span<const double> u,
                                    std::span<const double> w, std::span<double> next,
                                    std::span<double> reward,
                                    std::span<std::uint8_t> terminal) const;
  // The most rows the compiler gives step_batch at once: small for a model of per-sample calls
  // (the x and u it fills stay in cache), large for one whose calls are expensive.
  [[nodiscard]] virtual std::size_t batch_size() const { return 64; }

  // What "reaching the goal" means for policy evaluation: a set of states, or none. Evaluation
  // reports the first step k whose state x_k is in it.
  [[nodiscard]] virtual bool has_goal() const { return false; }
  [[nodiscard]] virtual bool in_goal(std::span<const double> /*x*/) const { return false; }

  [[nodiscard]] virtual Drawing drawing() const { return {}; }
  // The background field of the drawing at state x (for the navigation problem, its damping).
  [[nodiscard]] virtual double background(std::span<const double> /*x*/) const { return 0.0; }
};

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fuzzyq/model.hpp"
#include "fuzzyq/ode45.hpp"

namespace fuzzyq {

// A model whose dynamics, reward, terminal and goal are expressions in a problem file, parsed with
// muParser: no compiler needed. Two kinds:
// - ode: the right-hand sides x' = f(x, u), one per state component, integrated over the sample
//   time by Runge-Kutta 4 (`substeps` steps), adaptive Dormand-Prince 5(4) (Odeint's), or GNU
//   Octave's ode45 reproduced to the bit (fuzzyq/ode45.hpp);
// - map: the next state directly, x_{k+1} = f(x_k, u_k).
// After the step each component may be wrapped into its bounds [lower, upper), clipped to them, or
// clipped on one side only (a concentration that cannot fall below its lower bound).
// The expressions name the state and action components, the constants and the variables; reward
// and terminal also see the next state as next_<name>. A model with disturbances (noise) names
// them too, in the dynamics, reward, terminal and variables: in an ode model a disturbance is held
// constant over the sample time. Terminal is true where its expression is
// nonzero; the goal (a set of states, for evaluation) likewise.
//
// Variables are named intermediate quantities of the states and actions (a mass matrix's entries,
// its determinant), each an expression in the states, actions, constants and the variables before
// it, evaluated in order wherever the state changes: at every stage of the integrator for the
// derivatives, and at (x, u) for the reward and the terminal test. The goal sees the variables
// that use no action.
//
// Each thread evaluates with parsers of its own (muParser's parsers are not reentrant), made on the
// thread's first step.
// A mistake in one expression: `key` names it as a problem file does ("constants.J",
// "variables.det", "derivatives[1]", "next[0]", "reward", "terminal", "goal"), so that a reader can
// point at its line.
class ExpressionError : public std::invalid_argument {
 public:
  ExpressionError(std::string key, const std::string& what)
      : std::invalid_argument(what), key_(std::move(key)) {}
  [[nodiscard]] const std::string& key() const noexcept { return key_; }

 private:
  std::string key_;
};

class ExpressionModel final : public Model {
 public:
  enum class Kind { ode, map };
  enum class Integrator { rk4, dopri5, ode45 };
  enum class AfterStep { none, clip, wrap, clip_below, clip_above };

  struct Spec {
    std::string name = "expression";
    Kind kind = Kind::ode;
    std::vector<std::string> state_names;
    std::vector<std::string> state_units;
    std::vector<std::string> action_names;
    std::vector<std::string> action_units;
    Box bounds;
    std::vector<AfterStep> after_step;  // per state component
    double sample_time = 1.0;
    Integrator integrator = Integrator::rk4;
    std::size_t substeps = 1;  // rk4
    double rel_tol = 1e-3;     // dopri5: MATLAB ode45's defaults
    double abs_tol = 1e-6;
    // ode45: its steps, norm and output times; its tolerances are rel_tol and abs_tol above (the
    // model's constructor copies them in).
    Ode45Options ode45;
    // Named constants in the order given; each is a number or an expression in earlier ones.
    std::vector<std::pair<std::string, std::string>> constants;
    // Named intermediate expressions in the order given (see above).
    std::vector<std::pair<std::string, std::string>> variables;
    std::vector<std::string> dynamics;  // derivatives (ode) or next states (map)
    std::string reward;
    std::string terminal;  // empty: never
    std::string goal;      // empty: no goal set
    double max_abs_reward = 0.0;
    // Disturbances, by name; none: a deterministic model.
    std::vector<Noise> noise;
  };

  // Parses every expression once and evaluates the constants; ExpressionError names the
  // expression, its text and what is wrong (a syntax error, or a name that is not a state, action,
  // next state, constant or variable there, with the known names); std::invalid_argument names the
  // field of the spec that is inconsistent.
  explicit ExpressionModel(Spec spec);
  ~ExpressionModel() override;

  [[nodiscard]] const Spec& spec() const noexcept { return spec_; }

  [[nodiscard]] std::string name() const override { return spec_.name; }
  [[nodiscard]] std::size_t state_dim() const override { return spec_.state_names.size(); }
  [[nodiscard]] std::size_t action_dim() const override { return spec_.action_names.size(); }
  [[nodiscard]] Box state_bounds() const override { return spec_.bounds; }
  [[nodiscard]] double sample_time() const override { return spec_.sample_time; }
  [[nodiscard]] std::vector<std::string> state_names() const override { return spec_.state_names; }
  [[nodiscard]] std::vector<std::string> action_names() const override {
    return spec_.action_names;
  }
  [[nodiscard]] std::vector<std::string> state_units() const override { return spec_.state_units; }
  [[nodiscard]] std::vector<std::string> action_units() const override {
    return spec_.action_units;
  }
  // The constants' values.
  [[nodiscard]] std::vector<std::pair<std::string, double>> parameters() const override;
  // Everything else that defines the model, one "key = value" line each, in a fixed order.
  [[nodiscard]] std::string definition() const override;
  [[nodiscard]] double max_abs_reward() const override { return spec_.max_abs_reward; }
  [[nodiscard]] std::vector<Noise> noise() const override { return spec_.noise; }
  // The nominal model: every disturbance at its mean.
  StepOutcome step(std::span<const double> x, std::span<const double> u,
                   std::span<double> next) const override;
  StepOutcome step_disturbed(std::span<const double> x, std::span<const double> u,
                             std::span<const double> w, std::span<double> next) const override;
  [[nodiscard]] bool has_goal() const override { return !spec_.goal.empty(); }
  [[nodiscard]] bool in_goal(std::span<const double> x) const override;

 private:
  struct Evaluator;
  struct PerThread;
  Spec spec_;
  std::vector<double> constant_values_;
  std::vector<double> nominal_noise_;
  std::unique_ptr<PerThread> per_thread_;
};

[[nodiscard]] const char* to_string(ExpressionModel::Kind kind) noexcept;
[[nodiscard]] const char* to_string(ExpressionModel::Integrator integrator) noexcept;
[[nodiscard]] const char* to_string(ExpressionModel::AfterStep after) noexcept;

}  // namespace fuzzyq

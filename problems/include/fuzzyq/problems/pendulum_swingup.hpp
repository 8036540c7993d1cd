// SPDX-License-Identifier: MIT
#pragma once

#include <numbers>
#include <string>

#include "fuzzyq/model.hpp"
#include "fuzzyq/problems/registry.hpp"

namespace fuzzyq {

// The toolbox's inverted pendulum swing-up (ApproxRL's ipsetup): a weight on a rod driven by a DC
// motor, J a'' = m g l sin(a) - (b + K^2/R) a' + (K/R) u with J = J_0 + m l^2; a = 0 is upright
// and +-pi hanging. u is saturated to +-max_voltage, one step is `substeps` Runge-Kutta 4 steps
// over Ts, then the angle wraps into [-pi, pi) and the velocity is clipped to +-max_velocity.
// Reward on the current state: -x' diag(q_angle, q_velocity) x - r_voltage u^2. The goal set of
// evaluation: upright and nearly still, |a| <= goal_angle and |a'| <= goal_velocity.
class PendulumSwingupModel final : public Model {
 public:
  struct Settings {
    double mass = 0.055;              // m (kg)
    double gravity = 9.81;            // g (m/s^2)
    double length = 0.042;            // l (m): the weight's distance from the axis
    double base_inertia = 9.396e-5;   // J_0 (kg m^2): J = J_0 + m l^2
    double damping = 3e-6;            // b (N m s/rad)
    double torque_constant = 0.0536;  // K (N m/A)
    double resistance = 9.5;          // R (ohm)
    double sample_time = 0.005;
    double substeps = 1;
    double max_voltage = 3.0;
    double max_velocity = 15 * std::numbers::pi;
    double q_angle = 5.0;
    double q_velocity = 0.1;
    double r_voltage = 1.0;
    double goal_angle = 0.1;     // rad
    double goal_velocity = 0.5;  // rad/s
  };

  explicit PendulumSwingupModel(Settings settings);

  [[nodiscard]] std::string name() const override { return "pendulum-swingup"; }
  [[nodiscard]] std::size_t state_dim() const override { return 2; }
  [[nodiscard]] std::size_t action_dim() const override { return 1; }
  [[nodiscard]] Box state_bounds() const override;
  [[nodiscard]] double sample_time() const override { return settings_.sample_time; }
  [[nodiscard]] std::vector<std::string> state_names() const override {
    return {"angle", "velocity"};
  }
  [[nodiscard]] std::vector<std::string> action_names() const override { return {"voltage"}; }
  [[nodiscard]] std::vector<std::string> state_units() const override { return {"rad", "rad/s"}; }
  [[nodiscard]] std::vector<std::string> action_units() const override { return {"V"}; }
  [[nodiscard]] std::vector<std::pair<std::string, double>> parameters() const override;
  [[nodiscard]] double max_abs_reward() const override;
  StepOutcome step(std::span<const double> x, std::span<const double> u,
                   std::span<double> next) const override;
  [[nodiscard]] bool has_goal() const override { return true; }
  [[nodiscard]] bool in_goal(std::span<const double> x) const override;
  [[nodiscard]] Drawing drawing() const override;

 private:
  Settings settings_;
  double inertia_;  // J
};

// The registry entry: the toolbox's sample grid (21 x 21 centers over the bounds, -pi and +pi two
// separate centers; voltages {-3, 0, 3}; gamma 0.98, delta 0.1).
[[nodiscard]] BuiltinProblem pendulum_swingup_entry();

}  // namespace fuzzyq

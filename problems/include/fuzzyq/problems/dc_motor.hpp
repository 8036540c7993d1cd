// SPDX-License-Identifier: MIT
#pragma once

#include <numbers>
#include <string>

#include "fuzzyq/linear_system.hpp"
#include "fuzzyq/model.hpp"
#include "fuzzyq/problems/registry.hpp"

namespace fuzzyq {

// The toolbox's DC motor (ApproxRL's dcsetup): state x = (angle, angular velocity), input voltage
// u. The continuous-time system x' = A_c x + B_c u with A_c = [[0, 1], [0, -b/J - K^2/(R J)]] and
// B_c = [0, K/(R J)] is discretized exactly with a zero-order hold over Ts. After a step the
// velocity is clipped to +-max_velocity and the angle either clipped to +-pi (dc-motor) or wrapped
// into [-pi, pi) (dc-motor-wrap). Reward on the current state: -x' diag(q_angle, q_velocity) x -
// r_voltage u^2 (regulation to the origin); no terminal states, no goal set.
class DcMotorModel final : public Model {
 public:
  struct Settings {
    double inertia = 3.24e-5;          // J (kg m^2)
    double damping = 3e-6;             // b (N m s/rad)
    double torque_constant = 53.6e-3;  // K (N m/A)
    double resistance = 9.5;           // R (ohm)
    double sample_time = 0.005;
    double max_velocity = 16 * std::numbers::pi;
    double max_voltage = 10.0;  // u is saturated to +-this
    double q_angle = 5.0;
    double q_velocity = 0.01;
    double r_voltage = 0.01;
    bool wrap_angle = false;
  };

  DcMotorModel(std::string name, Settings settings);

  [[nodiscard]] std::string name() const override { return name_; }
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
  [[nodiscard]] Drawing drawing() const override;

  // The discretized system (A_d, B_d).
  [[nodiscard]] const DiscreteLinearSystem& discrete() const noexcept { return discrete_; }

 private:
  std::string name_;
  Settings settings_;
  DiscreteLinearSystem discrete_;
};

// The registry entries: the toolbox's sample grid (11 x 11 centers over the bounds, voltages
// {-10, -5, 0, 5, 10}, gamma 0.95, delta 0.01), the angle clipped or wrapped.
[[nodiscard]] BuiltinProblem dc_motor_entry(bool wrap_angle);

}  // namespace fuzzyq

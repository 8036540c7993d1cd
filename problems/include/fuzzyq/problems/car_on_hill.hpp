// SPDX-License-Identifier: MIT
#pragma once

#include <string>

#include "fuzzyq/model.hpp"
#include "fuzzyq/problems/registry.hpp"

namespace fuzzyq {

// The car on the hill (Ernst, Geurts and Wehenkel 2005, as in the toolbox): position p and speed s
// of a car of mass m on the hill H(p), H'(p) = 2p + 1 and H''(p) = 2 for p < 0, H'(p) = (1 +
// 5p^2)^-1.5 and H''(p) = -15 p (1 + 5p^2)^-2.5 otherwise; p' = s, s' = (u/m - g H' - s^2 H' H'') /
// (1 + H'^2). One step is `substeps` Runge-Kutta 4 steps over Ts. Reward and terminal are decided
// on the next state: inside |p| <= 1, |s| <= 3 reward 0 and not terminal; otherwise terminal, with
// reward +1 when p > 1 and |s| <= 3 (the car left on the right at an admissible speed), else -1.
// That exit is the goal set of evaluation.
class CarOnHillModel final : public Model {
 public:
  struct Settings {
    double mass = 1.0;
    double gravity = 9.81;
    double sample_time = 0.1;
    double substeps = 10;
    double max_position = 1.0;
    double max_speed = 3.0;
  };

  explicit CarOnHillModel(Settings settings);

  [[nodiscard]] std::string name() const override { return "car-on-hill"; }
  [[nodiscard]] std::size_t state_dim() const override { return 2; }
  [[nodiscard]] std::size_t action_dim() const override { return 1; }
  [[nodiscard]] Box state_bounds() const override;
  [[nodiscard]] double sample_time() const override { return settings_.sample_time; }
  [[nodiscard]] std::vector<std::string> state_names() const override {
    return {"position", "speed"};
  }
  [[nodiscard]] std::vector<std::string> action_names() const override { return {"force"}; }
  [[nodiscard]] std::vector<std::string> state_units() const override { return {"m", "m/s"}; }
  [[nodiscard]] std::vector<std::string> action_units() const override { return {"N"}; }
  [[nodiscard]] std::vector<std::pair<std::string, double>> parameters() const override;
  [[nodiscard]] double max_abs_reward() const override { return 1.0; }
  StepOutcome step(std::span<const double> x, std::span<const double> u,
                   std::span<double> next) const override;
  [[nodiscard]] bool has_goal() const override { return true; }
  [[nodiscard]] bool in_goal(std::span<const double> x) const override;
  [[nodiscard]] Drawing drawing() const override;
  // The drawing's background: the height H(p) of the hill.
  [[nodiscard]] double background(std::span<const double> x) const override;

 private:
  Settings settings_;
};

// The registry entry: the toolbox's sample grid (21 x 21 centers over the bounds, forces {-4, 4},
// gamma 0.95, delta 0.001).
[[nodiscard]] BuiltinProblem car_on_hill_entry();

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

#include <vector>

#include "fuzzyq/model.hpp"

namespace fuzzyq {

// One Gaussian bump of the damping landscape, eq. (14).
struct DampingBump {
  double height;   // b_i
  double gx, gy;   // center (g_x,i, g_y,i)
  double sigma_x;  // sigma_x,i
  double sigma_y;  // sigma_y,i
};

// b(cx, cy) = b0 + sum_i b_i exp(-(cx - g_x,i)^2 / sigma_x,i^2 - (cy - g_y,i)^2 / sigma_y,i^2).
struct DampingLandscape {
  double b0 = 0.5;
  std::vector<DampingBump> bumps;

  [[nodiscard]] double operator()(double cx, double cy) const;

  static DampingLandscape uniform();  // section 6.1: b = 0.5
  // Section 6.2: b0 = 0.5, bumps of height 8 at (0, -2.3) with sigmas (2.5, 1.5) and at (4.7, 1)
  // with sigmas (1.5, 2). The paper's text prints sigma_x,2 where sigma_y,1 is meant.
  static DampingLandscape varying();
};

// The paper's 2-D navigation problem (section 6): a unit point mass with state
// [cx, cy, vx, vy], force u = [ux, uy], and dynamics eq. (11), c'' = u - b(c) c'. One step
// integrates eq. (11) over Ts with adaptive Dormand-Prince 5(4) and MATLAB ode45's default
// tolerances (the paper's footnote 7), then saturates positions to [-5, 5] and velocities to [-2,
// 2] (Table 1). Reward eq. (12): 10 when ||x||_inf <= 0.1 for the state x the action is taken in,
// else 0.
class NavigationModel final : public Model {
 public:
  struct Settings {
    double sample_time = 0.2;
    double rel_tol = 1e-3;
    double abs_tol = 1e-6;
    double position_bound = 5.0;
    double velocity_bound = 2.0;
    double goal_radius = 0.1;  // the inf-norm ball of eq. (12)
    double goal_reward = 10.0;
  };

  explicit NavigationModel(DampingLandscape damping);
  NavigationModel(DampingLandscape damping, Settings settings);

  [[nodiscard]] std::size_t state_dim() const override { return 4; }
  [[nodiscard]] std::size_t action_dim() const override { return 2; }
  [[nodiscard]] Box state_bounds() const override;
  [[nodiscard]] double sample_time() const override { return settings_.sample_time; }
  [[nodiscard]] std::vector<std::string> state_names() const override {
    return {"cx", "cy", "vx", "vy"};
  }
  [[nodiscard]] std::vector<std::string> action_names() const override { return {"ux", "uy"}; }
  [[nodiscard]] std::vector<std::pair<std::string, double>> parameters() const override;
  [[nodiscard]] double max_abs_reward() const override { return settings_.goal_reward; }
  StepOutcome step(std::span<const double> x, std::span<const double> u,
                   std::span<double> next) const override;

  [[nodiscard]] const DampingLandscape& damping() const noexcept { return damping_; }
  [[nodiscard]] const Settings& settings() const noexcept { return settings_; }

 private:
  DampingLandscape damping_;
  Settings settings_;
};

}  // namespace fuzzyq

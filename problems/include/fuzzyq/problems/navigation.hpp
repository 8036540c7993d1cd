// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include "fuzzyq/model.hpp"
#include "fuzzyq/problem.hpp"
#include "fuzzyq/problems/registry.hpp"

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
// else 0; that ball is also the goal set of evaluation.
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

  // `name` is the registry name the model is recorded under (navigation-uniform, ...).
  NavigationModel(std::string name, DampingLandscape damping);
  NavigationModel(std::string name, DampingLandscape damping, Settings settings);

  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] std::size_t state_dim() const override { return 4; }
  [[nodiscard]] std::size_t action_dim() const override { return 2; }
  [[nodiscard]] Box state_bounds() const override;
  [[nodiscard]] double sample_time() const override { return settings_.sample_time; }
  [[nodiscard]] std::vector<std::string> state_names() const override {
    return {"cx", "cy", "vx", "vy"};
  }
  [[nodiscard]] std::vector<std::string> action_names() const override { return {"ux", "uy"}; }
  [[nodiscard]] std::vector<std::string> state_units() const override {
    return {"m", "m", "m/s", "m/s"};
  }
  [[nodiscard]] std::vector<std::string> action_units() const override { return {"N", "N"}; }
  [[nodiscard]] std::vector<std::pair<std::string, double>> parameters() const override;
  [[nodiscard]] double max_abs_reward() const override { return settings_.goal_reward; }
  StepOutcome step(std::span<const double> x, std::span<const double> u,
                   std::span<double> next) const override;
  [[nodiscard]] bool has_goal() const override { return true; }
  [[nodiscard]] bool in_goal(std::span<const double> x) const override;
  [[nodiscard]] Drawing drawing() const override;
  [[nodiscard]] double background(std::span<const double> x) const override {
    return damping_(x[0], x[1]);
  }

  [[nodiscard]] const DampingLandscape& damping() const noexcept { return damping_; }
  [[nodiscard]] const Settings& settings() const noexcept { return settings_; }

 private:
  std::string name_;
  DampingLandscape damping_;
  Settings settings_;
};

// Section 6.1: uniform damping; cx and cy centers {-5, -2, -0.3, -0.1, 0, 0.1, 0.3, 2, 5}.
[[nodiscard]] Problem navigation_uniform_problem();

// Section 6.2: damping eq. (14). The paper shows these position centers only in its Fig. 3; ours
// are documented (with why) in docs/REPRODUCTION.md and listed by the two functions below.
[[nodiscard]] Problem navigation_varying_problem();

[[nodiscard]] std::vector<double> paper_position_centers();           // 6.1, cx and cy
[[nodiscard]] std::vector<double> varying_cx_centers();               // 6.2, ours
[[nodiscard]] std::vector<double> varying_cy_centers();               // 6.2, ours
[[nodiscard]] std::vector<double> paper_velocity_centers();           // {-2, 0, 2}
[[nodiscard]] std::vector<std::vector<double>> paper_force_values();  // {-1, 0, 1} x {-1, 0, 1}

// The registry entries of the two scenarios.
[[nodiscard]] BuiltinProblem navigation_uniform_entry();
[[nodiscard]] BuiltinProblem navigation_varying_entry();

}  // namespace fuzzyq

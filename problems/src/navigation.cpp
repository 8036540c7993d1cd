// SPDX-License-Identifier: MIT
#include "fuzzyq/problems/navigation.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <memory>

#include "builtin_helpers.hpp"
#include "fuzzyq/integrators.hpp"

namespace fuzzyq {

double DampingLandscape::operator()(double cx, double cy) const {
  double b = b0;
  for (const DampingBump& g : bumps) {
    const double ex = (cx - g.gx) / g.sigma_x;
    const double ey = (cy - g.gy) / g.sigma_y;
    b += g.height * std::exp(-ex * ex - ey * ey);
  }
  return b;
}

DampingLandscape DampingLandscape::uniform() { return {0.5, {}}; }

DampingLandscape DampingLandscape::varying() {
  return {0.5, {{8.0, 0.0, -2.3, 2.5, 1.5}, {8.0, 4.7, 1.0, 1.5, 2.0}}};
}

NavigationModel::NavigationModel(std::string name, DampingLandscape damping)
    : NavigationModel(std::move(name), std::move(damping), Settings{}) {}

NavigationModel::NavigationModel(std::string name, DampingLandscape damping, Settings settings)
    : name_(std::move(name)), damping_(std::move(damping)), settings_(settings) {}

std::vector<std::pair<std::string, double>> NavigationModel::parameters() const {
  std::vector<std::pair<std::string, double>> p = {{"sample_time", settings_.sample_time},
                                                   {"rel_tol", settings_.rel_tol},
                                                   {"abs_tol", settings_.abs_tol},
                                                   {"position_bound", settings_.position_bound},
                                                   {"velocity_bound", settings_.velocity_bound},
                                                   {"goal_radius", settings_.goal_radius},
                                                   {"goal_reward", settings_.goal_reward},
                                                   {"b0", damping_.b0}};
  for (std::size_t i = 0; i < damping_.bumps.size(); ++i) {
    const DampingBump& g = damping_.bumps[i];
    const std::string k = "bump" + std::to_string(i + 1) + "_";
    p.insert(p.end(), {{k + "height", g.height},
                       {k + "gx", g.gx},
                       {k + "gy", g.gy},
                       {k + "sigma_x", g.sigma_x},
                       {k + "sigma_y", g.sigma_y}});
  }
  return p;
}

Box NavigationModel::state_bounds() const {
  const double p = settings_.position_bound;
  const double v = settings_.velocity_bound;
  return {{-p, -p, -v, -v}, {p, p, v, v}};
}

StepOutcome NavigationModel::step(std::span<const double> x, std::span<const double> u,
                                  std::span<double> next) const {
  using State = std::array<double, 4>;
  assert(x.size() == 4 && u.size() == 2 && next.size() == 4);

  const double ux = u[0];
  const double uy = u[1];
  // Eq. (11) as a first-order system in (cx, cy, vx, vy).
  const auto rhs = [&](const State& s, State& ds, double /*t*/) {
    const double b = damping_(s[0], s[1]);
    ds[0] = s[2];
    ds[1] = s[3];
    ds[2] = ux - b * s[2];
    ds[3] = uy - b * s[3];
  };
  State s{x[0], x[1], x[2], x[3]};
  dormand_prince(rhs, s, settings_.sample_time, settings_.rel_tol, settings_.abs_tol);

  const double p = settings_.position_bound;
  const double v = settings_.velocity_bound;
  next[0] = std::clamp(s[0], -p, p);
  next[1] = std::clamp(s[1], -p, p);
  next[2] = std::clamp(s[2], -v, v);
  next[3] = std::clamp(s[3], -v, v);
  return {in_goal(x) ? settings_.goal_reward : 0.0, false};
}

bool NavigationModel::in_goal(std::span<const double> x) const {
  const double norm =
      std::max({std::fabs(x[0]), std::fabs(x[1]), std::fabs(x[2]), std::fabs(x[3])});
  return norm <= settings_.goal_radius;
}

Drawing NavigationModel::drawing() const {
  Drawing d;
  d.slice = {0.0, 0.0, 0.0, 0.0};
  const double p = settings_.position_bound;
  // The paper's four corners at rest, and four starts on either side of the damping bumps.
  d.starts = {{-p, -p, 0, 0}, {-p, p, 0, 0},  {p, -p, 0, 0}, {p, p, 0, 0},
              {-1, 4, 0, 0},  {3, 0.5, 0, 0}, {0, -4, 0, 0}, {-3.5, -1, 0, 0}};
  d.seconds = 15.0;
  d.background_label = "damping b(cx, cy)";
  d.actions_as_arrows = true;
  return d;
}

std::vector<double> paper_position_centers() { return {-5, -2, -0.3, -0.1, 0, 0.1, 0.3, 2, 5}; }

// The paper's goal points (-0.3 ... 0.3) are kept. Around bump 1 at (0, -2.3), sigma (2.5, 1.5):
// cx gets centers at +-1 and +-2.5 (one sigma_x), cy at -2.3 and one sigma_y either side (-3.8,
// -0.8). Around bump 2 at (4.7, 1), sigma (1.5, 2): cx gets 4.7 and 3.2 (one sigma_x inside the
// border), cy gets 1 and 3 (one sigma_y above; -0.8 already serves below).
std::vector<double> varying_cx_centers() {
  return {-5, -2.5, -1, -0.3, -0.1, 0, 0.1, 0.3, 1, 2.5, 3.2, 4.7, 5};
}
std::vector<double> varying_cy_centers() {
  return {-5, -3.8, -2.3, -0.8, -0.3, -0.1, 0, 0.1, 0.3, 1, 3, 5};
}

std::vector<double> paper_velocity_centers() { return {-2, 0, 2}; }
std::vector<std::vector<double>> paper_force_values() { return {{-1, 0, 1}, {-1, 0, 1}}; }

namespace {

constexpr double kHuge = std::numeric_limits<double>::max();
using detail::kTiny;
using detail::parameter;

std::vector<ParameterSpec> common_parameters() {
  const NavigationModel::Settings s;
  return {
      {"sample_time", s.sample_time, kTiny, 1e3, "seconds between decisions (Ts)"},
      {"rel_tol", s.rel_tol, kMinRelTol, 1.0, "relative tolerance of Dormand-Prince 5(4)"},
      {"abs_tol", s.abs_tol, kMinAbsTol, 1.0, "absolute tolerance of Dormand-Prince 5(4)"},
      {"position_bound", s.position_bound, kTiny, kHuge, "positions saturate at +-this (m)"},
      {"velocity_bound", s.velocity_bound, kTiny, kHuge, "velocities saturate at +-this (m/s)"},
      {"goal_radius", s.goal_radius, 0.0, kHuge, "the goal is ||x||_inf <= this"},
      {"goal_reward", s.goal_reward, -kHuge, kHuge, "reward for an action taken in the goal"},
      {"b0", 0.5, 0.0, kHuge, "base damping (kg/s)"},
  };
}

NavigationModel::Settings settings_of(const ParameterValues& v) {
  return {parameter(v, "sample_time"),    parameter(v, "rel_tol"),
          parameter(v, "abs_tol"),        parameter(v, "position_bound"),
          parameter(v, "velocity_bound"), parameter(v, "goal_radius"),
          parameter(v, "goal_reward")};
}

Problem navigation(std::string name, std::shared_ptr<const NavigationModel> model,
                   std::vector<double> cx, std::vector<double> cy) {
  const double v = model->settings().velocity_bound;
  const std::vector<double> velocities = {-v, 0.0, v};
  ProductPartition partition({TriangularPartition(std::move(cx)),
                              TriangularPartition(std::move(cy)), TriangularPartition(velocities),
                              TriangularPartition(velocities)});
  return Problem{std::move(name), std::move(model), std::move(partition),
                 ActionGrid(paper_force_values())};
}

// The paper's centers are fixed numbers inside the default +-5 box; with another position bound
// the outer ones move to it.
std::vector<double> scaled(std::vector<double> c, double bound) {
  for (double& x : c) x *= bound / 5.0;
  return c;
}

Problem navigation_from(const ParameterValues& v, const std::string& name,
                        const std::vector<double>& cx, const std::vector<double>& cy) {
  DampingLandscape damping{parameter(v, "b0"), {}};
  for (int i = 1; v.count(fmt::format("bump{}_height", i)) != 0; ++i) {
    const auto p = [&](const char* field) {
      return parameter(v, fmt::format("bump{}_{}", i, field));
    };
    damping.bumps.push_back({p("height"), p("gx"), p("gy"), p("sigma_x"), p("sigma_y")});
  }
  const NavigationModel::Settings s = settings_of(v);
  return navigation(name, std::make_shared<NavigationModel>(name, std::move(damping), s),
                    scaled(cx, s.position_bound), scaled(cy, s.position_bound));
}

const SolverOptions kPaperOptions{0.98, 0.01, 1000, 0};

}  // namespace

BuiltinProblem navigation_uniform_entry() {
  return {"navigation-uniform",
          "the paper's 2-D point mass (section 6.1): reach the origin, uniform damping",
          common_parameters(),
          [](const ParameterValues& v) {
            return navigation_from(v, "navigation-uniform", paper_position_centers(),
                                   paper_position_centers());
          },
          kPaperOptions};
}

BuiltinProblem navigation_varying_entry() {
  std::vector<ParameterSpec> params = common_parameters();
  const DampingLandscape d = DampingLandscape::varying();
  for (std::size_t i = 0; i < d.bumps.size(); ++i) {
    const DampingBump& g = d.bumps[i];
    const std::string k = fmt::format("bump{}_", i + 1);
    params.insert(params.end(), {{k + "height", g.height, 0.0, kHuge, "bump height b_i (kg/s)"},
                                 {k + "gx", g.gx, -kHuge, kHuge, "bump center g_x,i (m)"},
                                 {k + "gy", g.gy, -kHuge, kHuge, "bump center g_y,i (m)"},
                                 {k + "sigma_x", g.sigma_x, kTiny, kHuge, "bump width (m)"},
                                 {k + "sigma_y", g.sigma_y, kTiny, kHuge, "bump width (m)"}});
  }
  return {"navigation-varying",
          "the paper's 2-D point mass (section 6.2): reach the origin across two damping bumps",
          std::move(params),
          [](const ParameterValues& v) {
            return navigation_from(v, "navigation-varying", varying_cx_centers(),
                                   varying_cy_centers());
          },
          kPaperOptions};
}

Problem navigation_uniform_problem() { return make_problem("navigation-uniform"); }
Problem navigation_varying_problem() { return make_problem("navigation-varying"); }

}  // namespace fuzzyq

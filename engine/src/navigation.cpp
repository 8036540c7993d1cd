// SPDX-License-Identifier: MIT
#include "fuzzyq/navigation.hpp"

#include <algorithm>
#include <array>
#include <boost/numeric/odeint/integrate/integrate_adaptive.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <cassert>
#include <cmath>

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

NavigationModel::NavigationModel(DampingLandscape damping)
    : NavigationModel(std::move(damping), Settings{}) {}

NavigationModel::NavigationModel(DampingLandscape damping, Settings settings)
    : damping_(std::move(damping)), settings_(settings) {}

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
  namespace odeint = boost::numeric::odeint;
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
  auto stepper = odeint::make_controlled(settings_.abs_tol, settings_.rel_tol,
                                         odeint::runge_kutta_dopri5<State>());
  // Start with the whole interval: the controller shrinks the step until the error estimate passes.
  odeint::integrate_adaptive(stepper, rhs, s, 0.0, settings_.sample_time, settings_.sample_time);

  const double p = settings_.position_bound;
  const double v = settings_.velocity_bound;
  next[0] = std::clamp(s[0], -p, p);
  next[1] = std::clamp(s[1], -p, p);
  next[2] = std::clamp(s[2], -v, v);
  next[3] = std::clamp(s[3], -v, v);

  const double norm =
      std::max({std::fabs(x[0]), std::fabs(x[1]), std::fabs(x[2]), std::fabs(x[3])});
  return {norm <= settings_.goal_radius ? settings_.goal_reward : 0.0, false};
}

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#include "fuzzyq/problems/car_on_hill.hpp"

#include <cassert>
#include <cmath>
#include <memory>

#include "builtin_helpers.hpp"
#include "fuzzyq/integrators.hpp"

namespace fuzzyq {

CarOnHillModel::CarOnHillModel(Settings settings) : settings_(settings) {}

Box CarOnHillModel::state_bounds() const {
  return {{-settings_.max_position, -settings_.max_speed},
          {settings_.max_position, settings_.max_speed}};
}

std::vector<std::pair<std::string, double>> CarOnHillModel::parameters() const {
  const Settings& s = settings_;
  return {
      {"mass", s.mass},         {"gravity", s.gravity},           {"sample_time", s.sample_time},
      {"substeps", s.substeps}, {"max_position", s.max_position}, {"max_speed", s.max_speed}};
}

StepOutcome CarOnHillModel::step(std::span<const double> x, std::span<const double> u,
                                 std::span<double> next) const {
  assert(x.size() == 2 && u.size() == 1 && next.size() == 2);
  const Settings& s = settings_;
  const double force = u[0];
  const auto rhs = [&](std::span<const double> y, std::span<double> dy) {
    const double p = y[0], v = y[1];
    double h1, h2;  // H'(p), H''(p)
    if (p < 0) {
      h1 = 2 * p + 1;
      h2 = 2;
    } else {
      const double q = 1 + 5 * p * p;
      h1 = std::pow(q, -1.5);
      h2 = -15 * p * std::pow(q, -2.5);
    }
    dy[0] = v;
    dy[1] = (force / s.mass - s.gravity * h1 - v * v * h1 * h2) / (1 + h1 * h1);
  };
  next[0] = x[0];
  next[1] = x[1];
  runge_kutta4(rhs, next, s.sample_time, static_cast<std::size_t>(s.substeps));
  const bool inside = std::fabs(next[0]) <= s.max_position && std::fabs(next[1]) <= s.max_speed;
  if (inside) return {0.0, false};
  return {in_goal(next) ? 1.0 : -1.0, true};
}

bool CarOnHillModel::in_goal(std::span<const double> x) const {
  return x[0] > settings_.max_position && std::fabs(x[1]) <= settings_.max_speed;
}

Drawing CarOnHillModel::drawing() const {
  Drawing d;
  d.starts = {{-0.5, 0}, {0, 0}, {-0.9, 0}, {0.5, -1}};
  d.seconds = 10.0;
  d.background_label = "hill height H(p)";
  return d;
}

double CarOnHillModel::background(std::span<const double> x) const {
  const double p = x[0];
  return p < 0 ? p * p + p : p / std::sqrt(1 + 5 * p * p);
}

namespace {
using detail::kTiny;
using detail::parameter;
}  // namespace

BuiltinProblem car_on_hill_entry() {
  const CarOnHillModel::Settings s;
  std::vector<ParameterSpec> params = {
      {"mass", s.mass, kTiny, 1e6, "mass of the car m (kg)"},
      {"gravity", s.gravity, 0.0, 1e3, "gravity g (m/s^2)"},
      {"sample_time", s.sample_time, kTiny, 1e3, "seconds between decisions (Ts)"},
      {"substeps", s.substeps, 1, static_cast<double>(kMaxRk4Substeps),
       "Runge-Kutta 4 steps per sample time", true},
      {"max_position", s.max_position, kTiny, 1e6, "the car leaves at |p| > this (m)"},
      {"max_speed", s.max_speed, kTiny, 1e6, "and at |s| > this (m/s)"},
  };
  return {"car-on-hill",
          "Ernst et al.'s car on the hill: leave the valley on the right at a moderate speed",
          std::move(params),
          [](const ParameterValues& v) {
            CarOnHillModel::Settings st{parameter(v, "mass"),         parameter(v, "gravity"),
                                        parameter(v, "sample_time"),  parameter(v, "substeps"),
                                        parameter(v, "max_position"), parameter(v, "max_speed")};
            return detail::grid_problem("car-on-hill", std::make_shared<CarOnHillModel>(st),
                                        {21, 21}, {{-4.0, 4.0}});
          },
          SolverOptions{0.95, 0.001, 1000, 0}};
}

}  // namespace fuzzyq

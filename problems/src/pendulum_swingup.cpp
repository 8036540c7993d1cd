// SPDX-License-Identifier: MIT
#include "fuzzyq/problems/pendulum_swingup.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <memory>

#include "builtin_helpers.hpp"
#include "fuzzyq/integrators.hpp"
#include "fuzzyq/state_limits.hpp"

namespace fuzzyq {

PendulumSwingupModel::PendulumSwingupModel(Settings settings)
    : settings_(settings),
      inertia_(settings.base_inertia + settings.mass * settings.length * settings.length) {}

Box PendulumSwingupModel::state_bounds() const {
  const double pi = std::numbers::pi;
  return {{-pi, -settings_.max_velocity}, {pi, settings_.max_velocity}};
}

std::vector<std::pair<std::string, double>> PendulumSwingupModel::parameters() const {
  const Settings& s = settings_;
  return {{"mass", s.mass},
          {"gravity", s.gravity},
          {"length", s.length},
          {"base_inertia", s.base_inertia},
          {"damping", s.damping},
          {"torque_constant", s.torque_constant},
          {"resistance", s.resistance},
          {"sample_time", s.sample_time},
          {"substeps", s.substeps},
          {"max_voltage", s.max_voltage},
          {"max_velocity", s.max_velocity},
          {"q_angle", s.q_angle},
          {"q_velocity", s.q_velocity},
          {"r_voltage", s.r_voltage},
          {"goal_angle", s.goal_angle},
          {"goal_velocity", s.goal_velocity}};
}

double PendulumSwingupModel::max_abs_reward() const {
  const double pi = std::numbers::pi, v = settings_.max_velocity, u = settings_.max_voltage;
  return settings_.q_angle * pi * pi + settings_.q_velocity * v * v + settings_.r_voltage * u * u;
}

StepOutcome PendulumSwingupModel::step(std::span<const double> x, std::span<const double> u,
                                       std::span<double> next) const {
  assert(x.size() == 2 && u.size() == 1 && next.size() == 2);
  const Settings& s = settings_;
  const double volts = std::clamp(u[0], -s.max_voltage, s.max_voltage);
  const double j = inertia_;
  const auto rhs = [&](std::span<const double> y, std::span<double> dy) {
    dy[0] = y[1];
    dy[1] = (s.mass * s.gravity * s.length * std::sin(y[0]) -
             (s.damping + s.torque_constant * s.torque_constant / s.resistance) * y[1] +
             (s.torque_constant / s.resistance) * volts) /
            j;
  };
  next[0] = x[0];
  next[1] = x[1];
  runge_kutta4(rhs, next, s.sample_time, static_cast<std::size_t>(s.substeps));
  const double pi = std::numbers::pi;
  next[0] = wrap_into(next[0], -pi, pi);
  next[1] = std::clamp(next[1], -s.max_velocity, s.max_velocity);
  const double reward =
      -(s.q_angle * x[0] * x[0] + s.q_velocity * x[1] * x[1]) - s.r_voltage * volts * volts;
  return {reward, false};
}

bool PendulumSwingupModel::in_goal(std::span<const double> x) const {
  return std::fabs(x[0]) <= settings_.goal_angle && std::fabs(x[1]) <= settings_.goal_velocity;
}

Drawing PendulumSwingupModel::drawing() const {
  Drawing d;
  const double pi = std::numbers::pi;
  d.starts = {{-pi, 0}, {pi / 2, 0}, {-pi / 2, 0}, {0.5, -20}};
  d.seconds = 3.0;
  return d;
}

namespace {
using detail::kTiny;
using detail::parameter;
}  // namespace

BuiltinProblem pendulum_swingup_entry() {
  const PendulumSwingupModel::Settings s;
  std::vector<ParameterSpec> params = {
      {"mass", s.mass, kTiny, 1e6, "mass of the weight m (kg)"},
      {"gravity", s.gravity, 0.0, 1e3, "gravity g (m/s^2)"},
      {"length", s.length, kTiny, 1e3, "distance of the weight from the axis l (m)"},
      {"base_inertia", s.base_inertia, 0.0, 1e6, "J_0 (kg m^2); the inertia is J_0 + m l^2"},
      {"damping", s.damping, 0.0, 1e6, "viscous damping b (N m s/rad)"},
      {"torque_constant", s.torque_constant, kTiny, 1e6, "torque constant K (N m/A)"},
      {"resistance", s.resistance, kTiny, 1e9, "motor resistance R (ohm)"},
      {"sample_time", s.sample_time, kTiny, 1e3, "seconds between decisions (Ts)"},
      {"substeps", s.substeps, 1, static_cast<double>(kMaxRk4Substeps),
       "Runge-Kutta 4 steps per sample time", true},
      {"max_voltage", s.max_voltage, kTiny, 1e9, "voltage saturated to +-this (V)"},
      {"max_velocity", s.max_velocity, kTiny, 1e9, "velocity clipped to +-this (rad/s)"},
      {"q_angle", s.q_angle, 0.0, 1e9, "reward weight of angle^2"},
      {"q_velocity", s.q_velocity, 0.0, 1e9, "reward weight of velocity^2"},
      {"r_voltage", s.r_voltage, 0.0, 1e9, "reward weight of voltage^2"},
      {"goal_angle", s.goal_angle, 0.0, 4.0, "evaluation's goal: |angle| <= this (rad)"},
      {"goal_velocity", s.goal_velocity, 0.0, 1e9, "and |velocity| <= this (rad/s)"},
  };
  return {"pendulum-swingup",
          "the toolbox's underactuated pendulum: swing up from hanging and hold upright",
          std::move(params),
          [](const ParameterValues& v) {
            PendulumSwingupModel::Settings st;
            st.mass = parameter(v, "mass");
            st.gravity = parameter(v, "gravity");
            st.length = parameter(v, "length");
            st.base_inertia = parameter(v, "base_inertia");
            st.damping = parameter(v, "damping");
            st.torque_constant = parameter(v, "torque_constant");
            st.resistance = parameter(v, "resistance");
            st.sample_time = parameter(v, "sample_time");
            st.substeps = parameter(v, "substeps");
            st.max_voltage = parameter(v, "max_voltage");
            st.max_velocity = parameter(v, "max_velocity");
            st.q_angle = parameter(v, "q_angle");
            st.q_velocity = parameter(v, "q_velocity");
            st.r_voltage = parameter(v, "r_voltage");
            st.goal_angle = parameter(v, "goal_angle");
            st.goal_velocity = parameter(v, "goal_velocity");
            return detail::grid_problem("pendulum-swingup",
                                        std::make_shared<PendulumSwingupModel>(st), {21, 21},
                                        {{-3.0, 0.0, 3.0}});
          },
          SolverOptions{0.98, 0.1, 1000, 0}};
}

}  // namespace fuzzyq

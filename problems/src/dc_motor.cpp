// SPDX-License-Identifier: MIT
#include "fuzzyq/problems/dc_motor.hpp"

#include <algorithm>
#include <cassert>
#include <memory>
#include <numbers>

#include "builtin_helpers.hpp"
#include "fuzzyq/state_limits.hpp"

namespace fuzzyq {

namespace {
DiscreteLinearSystem discretize(const DcMotorModel::Settings& s) {
  const double j = s.inertia, b = s.damping, k = s.torque_constant, r = s.resistance;
  const double a[] = {0.0, 1.0, 0.0, -b / j - k * k / (r * j)};
  const double bc[] = {0.0, k / (r * j)};
  return zero_order_hold(a, bc, 2, 1, s.sample_time);
}
}  // namespace

DcMotorModel::DcMotorModel(std::string name, Settings settings)
    : name_(std::move(name)), settings_(settings), discrete_(discretize(settings_)) {}

Box DcMotorModel::state_bounds() const {
  const double pi = std::numbers::pi;
  return {{-pi, -settings_.max_velocity}, {pi, settings_.max_velocity}};
}

std::vector<std::pair<std::string, double>> DcMotorModel::parameters() const {
  const Settings& s = settings_;
  return {{"inertia", s.inertia},
          {"damping", s.damping},
          {"torque_constant", s.torque_constant},
          {"resistance", s.resistance},
          {"sample_time", s.sample_time},
          {"max_velocity", s.max_velocity},
          {"max_voltage", s.max_voltage},
          {"q_angle", s.q_angle},
          {"q_velocity", s.q_velocity},
          {"r_voltage", s.r_voltage}};
}

double DcMotorModel::max_abs_reward() const {
  const double pi = std::numbers::pi, v = settings_.max_velocity, u = settings_.max_voltage;
  return settings_.q_angle * pi * pi + settings_.q_velocity * v * v + settings_.r_voltage * u * u;
}

StepOutcome DcMotorModel::step(std::span<const double> x, std::span<const double> u,
                               std::span<double> next) const {
  assert(x.size() == 2 && u.size() == 1 && next.size() == 2);
  const double pi = std::numbers::pi;
  const double volts = std::clamp(u[0], -settings_.max_voltage, settings_.max_voltage);
  discrete_.step(x, std::span<const double>(&volts, 1), next);
  next[0] = settings_.wrap_angle ? wrap_into(next[0], -pi, pi) : std::clamp(next[0], -pi, pi);
  next[1] = std::clamp(next[1], -settings_.max_velocity, settings_.max_velocity);
  const double reward = -(settings_.q_angle * x[0] * x[0] + settings_.q_velocity * x[1] * x[1]) -
                        settings_.r_voltage * volts * volts;
  return {reward, false};
}

Drawing DcMotorModel::drawing() const {
  Drawing d;
  const double pi = std::numbers::pi;
  d.starts = {{-pi, 0}, {-pi / 2, 0}, {pi / 2, 0}, {pi, 0}, {0, -10 * pi}, {0, 10 * pi}};
  d.seconds = 1.0;
  return d;
}

namespace {
using detail::kTiny;
using detail::parameter;
}  // namespace

BuiltinProblem dc_motor_entry(bool wrap_angle) {
  const DcMotorModel::Settings s;
  std::vector<ParameterSpec> params = {
      {"inertia", s.inertia, kTiny, 1e6, "rotor inertia J (kg m^2)"},
      {"damping", s.damping, 0.0, 1e6, "viscous damping b (N m s/rad)"},
      {"torque_constant", s.torque_constant, kTiny, 1e6, "torque constant K (N m/A)"},
      {"resistance", s.resistance, kTiny, 1e9, "armature resistance R (ohm)"},
      {"sample_time", s.sample_time, kTiny, 1e3, "seconds between decisions (Ts)"},
      {"max_velocity", s.max_velocity, kTiny, 1e9, "velocity clipped to +-this (rad/s)"},
      {"max_voltage", s.max_voltage, kTiny, 1e9, "voltage saturated to +-this (V)"},
      {"q_angle", s.q_angle, 0.0, 1e9, "reward weight of angle^2"},
      {"q_velocity", s.q_velocity, 0.0, 1e9, "reward weight of velocity^2"},
      {"r_voltage", s.r_voltage, 0.0, 1e9, "reward weight of voltage^2"},
  };
  std::string name = wrap_angle ? "dc-motor-wrap" : "dc-motor";
  std::string description =
      wrap_angle ? "the toolbox's DC motor, angle wrapped into [-pi, pi): regulate to rest at 0"
                 : "the toolbox's DC motor (exact ZOH of a linear system): regulate to rest at 0";
  return {name, std::move(description), std::move(params),
          [name, wrap_angle](const ParameterValues& v) {
            DcMotorModel::Settings st{parameter(v, "inertia"),
                                      parameter(v, "damping"),
                                      parameter(v, "torque_constant"),
                                      parameter(v, "resistance"),
                                      parameter(v, "sample_time"),
                                      parameter(v, "max_velocity"),
                                      parameter(v, "max_voltage"),
                                      parameter(v, "q_angle"),
                                      parameter(v, "q_velocity"),
                                      parameter(v, "r_voltage"),
                                      wrap_angle};
            return detail::grid_problem(name, std::make_shared<DcMotorModel>(name, st), {11, 11},
                                        {{-10.0, -5.0, 0.0, 5.0, 10.0}});
          },
          SolverOptions{0.95, 0.01, 1000, 0}};
}

}  // namespace fuzzyq

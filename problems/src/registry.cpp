// SPDX-License-Identifier: MIT
#include "fuzzyq/problems/registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fuzzyq/problems/car_on_hill.hpp"
#include "fuzzyq/problems/dc_motor.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/problems/pendulum_swingup.hpp"

namespace fuzzyq {

const std::vector<BuiltinProblem>& builtin_problems() {
  static const std::vector<BuiltinProblem> table = {
      navigation_uniform_entry(), navigation_varying_entry(), dc_motor_entry(false),
      dc_motor_entry(true),       pendulum_swingup_entry(),   car_on_hill_entry(),
  };
  return table;
}

std::vector<std::string> problem_names() {
  std::vector<std::string> names;
  for (const BuiltinProblem& p : builtin_problems()) names.push_back(p.name);
  return names;
}

const BuiltinProblem& builtin_problem(std::string_view name) {
  for (const BuiltinProblem& p : builtin_problems()) {
    if (p.name == name) return p;
  }
  throw std::invalid_argument(
      fmt::format("unknown problem '{}' (known: {})", name, fmt::join(problem_names(), ", ")));
}

ParameterValues resolve_parameters(const BuiltinProblem& entry, const ParameterValues& overrides) {
  ParameterValues values;
  for (const ParameterSpec& s : entry.parameters) values[s.name] = s.value;
  for (const auto& item : overrides) {
    // Not a structured binding: clang 14 (the fuzzing build's) cannot capture one in a lambda.
    const std::string& name = item.first;
    const double value = item.second;
    const auto spec = std::find_if(entry.parameters.begin(), entry.parameters.end(),
                                   [&](const ParameterSpec& s) { return s.name == name; });
    if (spec == entry.parameters.end()) {
      std::vector<std::string> known;
      for (const ParameterSpec& s : entry.parameters) known.push_back(s.name);
      throw std::invalid_argument(fmt::format("problem '{}' has no parameter '{}' (known: {})",
                                              entry.name, name, fmt::join(known, ", ")));
    }
    if (!std::isfinite(value) || value < spec->min || value > spec->max) {
      throw std::invalid_argument(
          fmt::format("parameter '{}' of problem '{}' is {}, outside its range [{}, {}] ({})", name,
                      entry.name, value, spec->min, spec->max, spec->description));
    }
    if (spec->integer && value != std::floor(value)) {
      throw std::invalid_argument(
          fmt::format("parameter '{}' of problem '{}' is {}, but must be a whole number ({})", name,
                      entry.name, value, spec->description));
    }
    values[name] = value;
  }
  return values;
}

Problem make_problem(std::string_view name, const ParameterValues& overrides) {
  const BuiltinProblem& entry = builtin_problem(name);
  Problem p = entry.make(resolve_parameters(entry, overrides));
  validate(p);
  return p;
}

}  // namespace fuzzyq

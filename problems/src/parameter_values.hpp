// SPDX-License-Identifier: MIT
#pragma once

// Reading a built-in problem's resolved parameters (make_problem has filled in every default and
// checked every range before a factory sees them).
#include <fmt/format.h>
#include <stdexcept>
#include <string_view>

#include "fuzzyq/problems/registry.hpp"

namespace fuzzyq::detail {

inline double parameter(const ParameterValues& values, std::string_view name) {
  const auto it = values.find(name);
  if (it == values.end()) {
    throw std::logic_error(fmt::format("parameter '{}' was not resolved", name));
  }
  return it->second;
}

// The smallest value of a parameter that must be positive: the ranges are closed.
inline constexpr double kTiny = 1e-300;

}  // namespace fuzzyq::detail

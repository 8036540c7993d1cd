// SPDX-License-Identifier: MIT
#pragma once

// What the built-in problems' factories share: reading their resolved parameters (make_problem has
// filled in every default and checked every range before a factory sees them), and building the
// default problem on an evenly spaced grid over the model's bounds.
#include <fmt/format.h>
#include <stdexcept>
#include <string_view>

#include <memory>
#include <string>
#include <vector>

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

// The problem of `model` with counts[k] centers (linspace) over its bounds in each dimension.
inline Problem grid_problem(const std::string& name, std::shared_ptr<const Model> model,
                            const std::vector<std::size_t>& counts,
                            std::vector<std::vector<double>> actions) {
  const Box b = model->state_bounds();
  std::vector<TriangularPartition> dims;
  for (std::size_t k = 0; k < counts.size(); ++k)
    dims.push_back(TriangularPartition::uniform(b.lower[k], b.upper[k], counts[k]));
  return Problem{name, std::move(model), ProductPartition(std::move(dims)),
                 ActionGrid(std::move(actions))};
}

}  // namespace fuzzyq::detail

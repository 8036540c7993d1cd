// SPDX-License-Identifier: MIT
#include "fuzzyq/problem.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace fuzzyq {

const char* to_string(OutOfBounds policy) noexcept {
  switch (policy) {
    case OutOfBounds::warn:
      return "warn";
    case OutOfBounds::error:
      return "error";
    case OutOfBounds::ignore:
      return "ignore";
  }
  return "warn";
}

OutOfBounds parse_out_of_bounds(std::string_view text) {
  for (OutOfBounds p : {OutOfBounds::warn, OutOfBounds::error, OutOfBounds::ignore})
    if (text == to_string(p)) return p;
  throw std::invalid_argument(
      fmt::format("out_of_bounds = '{}' is not one of warn, error, ignore", text));
}

void validate(const Problem& problem) {
  if (!problem.model)
    throw std::invalid_argument(fmt::format("problem '{}' has no model", problem.name));
  const Model& m = *problem.model;
  if (problem.partition.dims() != m.state_dim()) {
    throw std::invalid_argument(
        fmt::format("problem '{}': the partition has {} dimensions but the model's state has {}",
                    problem.name, problem.partition.dims(), m.state_dim()));
  }
  if (problem.actions.dims() != m.action_dim()) {
    throw std::invalid_argument(
        fmt::format("problem '{}': the actions have {} dimensions but the model takes {}",
                    problem.name, problem.actions.dims(), m.action_dim()));
  }
}

Problem with_uniform_grid(Problem problem, const std::vector<std::size_t>& counts) {
  validate(problem);
  const ProductPartition& old = problem.partition;
  if (counts.size() != old.dims()) {
    throw std::invalid_argument(
        fmt::format("problem '{}' has {} state dimensions but the grid gives {} counts",
                    problem.name, old.dims(), counts.size()));
  }
  std::vector<TriangularPartition> dims;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    if (counts[k] < 2) {
      throw std::invalid_argument(
          fmt::format("grid count {} for dimension {} must be at least 2", counts[k], k));
    }
    const TriangularPartition& d = old.dim(k);
    const double lo = d.centers().front();
    if (d.is_periodic()) {
      std::vector<double> c = linspace(lo, lo + d.period(), counts[k] + 1);
      c.pop_back();  // lo + period is lo again
      dims.push_back(TriangularPartition::periodic(std::move(c), d.period()));
    } else {
      dims.push_back(TriangularPartition::uniform(lo, d.centers().back(), counts[k]));
    }
  }
  problem.partition = ProductPartition(std::move(dims));
  return problem;
}

GridShape grid_shape(const Problem& problem) {
  GridShape shape;
  for (std::size_t k = 0; k < problem.partition.dims(); ++k)
    shape.states.push_back(problem.partition.dim(k).size());
  for (const auto& values : problem.actions.values()) shape.actions.push_back(values.size());
  return shape;
}

}  // namespace fuzzyq

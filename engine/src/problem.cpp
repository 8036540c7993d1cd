// SPDX-License-Identifier: MIT
#include "fuzzyq/problem.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace fuzzyq {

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
  const Box bounds = problem.model->state_bounds();
  if (counts.size() != problem.model->state_dim()) {
    throw std::invalid_argument(
        fmt::format("problem '{}' has {} state dimensions but the grid gives {} counts",
                    problem.name, problem.model->state_dim(), counts.size()));
  }
  std::vector<TriangularPartition> dims;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    if (counts[k] < 2) {
      throw std::invalid_argument(
          fmt::format("grid count {} for dimension {} must be at least 2", counts[k], k));
    }
    dims.push_back(TriangularPartition::uniform(bounds.lower[k], bounds.upper[k], counts[k]));
  }
  problem.partition = ProductPartition(std::move(dims));
  return problem;
}

}  // namespace fuzzyq

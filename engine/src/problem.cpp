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

}  // namespace fuzzyq

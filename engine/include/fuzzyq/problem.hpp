// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <string>

#include "fuzzyq/action_grid.hpp"
#include "fuzzyq/model.hpp"
#include "fuzzyq/product_partition.hpp"

namespace fuzzyq {

// Everything fuzzy Q-iteration needs: the model, the fuzzy partition of its state space, and the
// discrete actions. theta is (partition.size() x actions.size()).
struct Problem {
  std::string name;
  std::shared_ptr<const Model> model;
  ProductPartition partition;
  ActionGrid actions;
};

// Throws std::invalid_argument when the parts disagree on dimensions.
void validate(const Problem& problem);

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzyq/action_grid.hpp"
#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/model.hpp"
#include "fuzzyq/product_partition.hpp"

namespace fuzzyq {

// What a compile does with next states outside the model's state bounds (a model that forgot to
// wrap an angle, say): the partition saturates them at its outer centres, which is rarely meant.
// warn: a warning with their count and the first of them; error: fuzzyq::InputError saying the
// same; ignore: nothing (a model that relies on the saturation).
enum class OutOfBounds { warn, error, ignore };
[[nodiscard]] const char* to_string(OutOfBounds policy) noexcept;
[[nodiscard]] OutOfBounds parse_out_of_bounds(std::string_view text);  // invalid_argument

// Everything fuzzy Q-iteration needs: the model, the fuzzy partition of its state space, and the
// discrete actions. theta is (partition.size() x actions.size()).
struct Problem {
  std::string name;
  std::shared_ptr<const Model> model;
  ProductPartition partition;
  ActionGrid actions;
  OutOfBounds out_of_bounds = OutOfBounds::warn;  // not part of the identity: it changes no bit
};

// Throws std::invalid_argument when the parts disagree on dimensions.
void validate(const Problem& problem);

// The same problem with its partition replaced by counts[k] evenly spaced centers in each
// dimension k (the way to try the method at any size): over the outer centers of a clamped
// dimension (linspace), around the circle of a periodic one (the seam one center). Throws
// std::invalid_argument naming a count below 2 or a count list of the wrong length.
[[nodiscard]] Problem with_uniform_grid(Problem problem, const std::vector<std::size_t>& counts);

// The grid shape of the problem's table: centers per state dimension, values per action dimension.
[[nodiscard]] GridShape grid_shape(const Problem& problem);

}  // namespace fuzzyq

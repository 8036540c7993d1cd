// SPDX-License-Identifier: MIT
#include "fuzzyq/action_grid.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace fuzzyq {

ActionGrid::ActionGrid(std::vector<std::vector<double>> values) : values_(std::move(values)) {
  if (values_.empty()) throw std::invalid_argument("an action grid needs at least 1 dimension");
  for (std::size_t k = 0; k < values_.size(); ++k) {
    const auto& v = values_[k];
    if (v.empty()) throw std::invalid_argument(fmt::format("action dimension {} has no values", k));
    for (std::size_t a = 0; a < v.size(); ++a) {
      if (!std::isfinite(v[a])) {
        throw std::invalid_argument(
            fmt::format("action dimension {} value {} is not finite ({})", k, a, v[a]));
      }
      if (std::find(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(a), v[a]) !=
          v.begin() + static_cast<std::ptrdiff_t>(a)) {
        throw std::invalid_argument(
            fmt::format("action dimension {} lists the value {} twice", k, v[a]));
      }
    }
    size_ *= v.size();
  }
}

void ActionGrid::action(std::size_t j, std::span<double> out) const {
  assert(out.size() == values_.size() && j < size_);
  for (std::size_t k = values_.size(); k-- > 0;) {
    out[k] = values_[k][j % values_[k].size()];
    j /= values_[k].size();
  }
}

std::vector<double> ActionGrid::action(std::size_t j) const {
  std::vector<double> u(values_.size());
  action(j, u);
  return u;
}

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#include "fuzzyq/model.hpp"

#include <fmt/format.h>

namespace fuzzyq {

namespace {
std::vector<std::string> numbered(const char* prefix, std::size_t n) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < n; ++k) names.push_back(fmt::format("{}{}", prefix, k));
  return names;
}
}  // namespace

std::vector<std::string> Model::state_names() const { return numbered("x", state_dim()); }
std::vector<std::string> Model::action_names() const { return numbered("u", action_dim()); }
std::vector<std::string> Model::state_units() const {
  return std::vector<std::string>(state_dim());
}
std::vector<std::string> Model::action_units() const {
  return std::vector<std::string>(action_dim());
}

}  // namespace fuzzyq

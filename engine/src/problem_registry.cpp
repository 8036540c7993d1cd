// SPDX-License-Identifier: MIT
#include "fuzzyq/problem_registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <stdexcept>

#include "fuzzyq/navigation_problem.hpp"

namespace fuzzyq {

std::vector<std::string> problem_names() { return {"navigation-uniform", "navigation-varying"}; }

Problem make_problem(const std::string& name) {
  if (name == "navigation-uniform") return navigation_uniform_problem();
  if (name == "navigation-varying") return navigation_varying_problem();
  throw std::invalid_argument(
      fmt::format("unknown problem '{}' (known: {})", name, fmt::join(problem_names(), ", ")));
}

}  // namespace fuzzyq

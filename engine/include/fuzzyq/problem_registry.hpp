// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include "fuzzyq/problem.hpp"

namespace fuzzyq {

// The problems that ship with the library, by the names the command line takes.
[[nodiscard]] std::vector<std::string> problem_names();

// Throws std::invalid_argument naming the unknown name and the known ones.
[[nodiscard]] Problem make_problem(const std::string& name);

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/solver_options.hpp"

namespace fuzzyq {

// A problem as a user states it: the problem itself (model, partition, actions) and the solver
// settings it asks for (gamma, delta, max_iter, bound, serial order, and the variants to solve).
struct ProblemDefinition {
  Problem problem;
  SolverOptions options;
  std::string description;
  std::vector<Variant> variants;  // empty: the caller's default
};

// A built-in problem with its default partition, actions and solver settings; std::invalid_argument
// for an unknown name.
[[nodiscard]] ProblemDefinition builtin_definition(std::string_view name);

// A problem file (TOML; the format is in docs/PROBLEM_FILES.md): a built-in model by name with its
// parameters, or a model of expressions; the partition of each state dimension; the actions; and
// the solver settings. Every mistake is refused with std::invalid_argument naming `origin` (the
// file), the line, the key and the value: unknown keys, wrong types, unsorted or duplicate
// centers, bounds that do not hold the centers, an empty action set, an unknown model or
// parameter, a parameter out of range, an expression that does not parse or names an unknown
// symbol, a count of right-hand sides that does not match the state.
[[nodiscard]] ProblemDefinition parse_problem_file(std::string_view text,
                                                   const std::string& origin);
// Reads and parses a file; std::invalid_argument naming it when it cannot be read.
[[nodiscard]] ProblemDefinition load_problem_file(const std::filesystem::path& path);

// The resolved problem file of a definition: every parameter, center, action and setting written
// out, so that parse_problem_file of it rebuilds the same problem (the same identity, bit for bit)
// with no other file. std::invalid_argument for a model that is neither built-in nor an expression
// model (a user's own C++ model cannot be rebuilt from text).
[[nodiscard]] std::string to_problem_file(const ProblemDefinition& definition);

}  // namespace fuzzyq

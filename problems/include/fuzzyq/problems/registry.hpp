// SPDX-License-Identifier: MIT
#pragma once

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver_options.hpp"

namespace fuzzyq {

// One named parameter of a built-in problem's model, with its default and the closed range it must
// lie in.
struct ParameterSpec {
  std::string name;
  double value;
  double min;
  double max;
  std::string description;
  bool integer = false;  // must be a whole number (a count of substeps, say)
};

using ParameterValues = std::map<std::string, double, std::less<>>;

// A problem that ships with the library: its model (built from parameter values), the default
// partition and actions, and the solver settings its source uses.
struct BuiltinProblem {
  std::string name;
  std::string description;
  std::vector<ParameterSpec> parameters;
  // The problem with every parameter given (defaults filled in and checked by make_problem).
  std::function<Problem(const ParameterValues&)> make;
  SolverOptions defaults;
};

// The table of built-in problems, in the order `fuzzyq problems` lists them. Adding a problem is
// one .hpp/.cpp pair in problems/ and one line in this table (problems/src/registry.cpp).
[[nodiscard]] const std::vector<BuiltinProblem>& builtin_problems();
[[nodiscard]] std::vector<std::string> problem_names();
// Throws std::invalid_argument naming the unknown name and the known ones.
[[nodiscard]] const BuiltinProblem& builtin_problem(std::string_view name);

// The defaults of `entry` with `overrides` applied; std::invalid_argument names an unknown
// parameter (and the known ones), or a value that is not finite, out of its range or not whole.
[[nodiscard]] ParameterValues resolve_parameters(const BuiltinProblem& entry,
                                                 const ParameterValues& overrides);

// The named problem with its default partition and actions, and its parameters overridden.
[[nodiscard]] Problem make_problem(std::string_view name, const ParameterValues& overrides = {});

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq::cli {

// A saved solution is the directory `fuzzyq solve --out DIR` writes: results.json (the metadata,
// docs/FORMATS.md) and theta-<variant>.npy. These are its format's name and version.
inline constexpr const char* kSolutionFormat = "fuzzyq-solution";
inline constexpr int kSolutionFormatVersion = 1;

// The metadata that identifies the problem of a solution: name, grid, model parameters, centers,
// actions, theta layout, and the format's name and version.
[[nodiscard]] nlohmann::json problem_identity(const Problem& problem, const std::string& grid);

// Writes theta-<variant>.npy for every result and then DIR/results.json, merging `extra` into it.
// results.json comes last: a directory that has it is complete.
void save_solution(const std::filesystem::path& dir, const Problem& problem,
                   const std::string& grid, const SolverOptions& options,
                   const std::vector<SolveResult>& results,
                   const nlohmann::json& extra = nlohmann::json::object());

struct Solution {
  std::filesystem::path dir;
  nlohmann::json doc;  // results.json
  Problem problem;     // rebuilt from the metadata, checked against it
  std::string variant;
  std::vector<double> theta;  // row-major, states x actions
  double gamma = 0.0;
};

// Loads DIR/results.json and the theta of `variant` ("" picks serial when present). Refuses, with
// a UsageError naming the file and the field, a file of another format or version, a problem whose
// centers, actions or parameters differ from what this library builds under that name, and a theta
// of the wrong shape.
[[nodiscard]] Solution load_solution(const std::filesystem::path& dir, const std::string& variant);

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#pragma once

// What identifies a problem in saved solutions and tables: the model's name, parameters and
// definition, the partition (centers and periods) and the actions, with the names and units that
// readers need. Not the problem's own name, which is only a label.
#include <nlohmann/json.hpp>
#include <string>

#include "fuzzyq/problem.hpp"

namespace fuzzyq::detail {

[[nodiscard]] nlohmann::json problem_identity(const Problem& problem);

// Throws std::invalid_argument naming `file` and the first identifying field in which `doc`
// differs from `problem`.
void check_identity(const nlohmann::json& doc, const Problem& problem, const std::string& file);

// Reads and parses a JSON file; std::invalid_argument naming it when it cannot.
[[nodiscard]] nlohmann::json read_json_file(const std::string& file);

// The JSON object's text `extra` merged into doc; std::invalid_argument when it is not an object.
void merge_json(nlohmann::json& doc, std::string_view extra);

// Pretty-printed, written atomically.
void write_json_file(const std::string& file, const nlohmann::json& doc);

}  // namespace fuzzyq::detail

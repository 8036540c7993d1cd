// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "fuzzyq/problem.hpp"

namespace fuzzyq::cli {

// The problem in a command's JSON output: its name, the model's name, names and units of the state
// and action components, sample time, centers and actions.
[[nodiscard]] nlohmann::json problem_json(const Problem& problem);

// Pretty-printed, written atomically.
void write_json(const std::filesystem::path& path, const nlohmann::json& doc);

}  // namespace fuzzyq::cli

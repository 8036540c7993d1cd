// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <string_view>

#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/problem.hpp"

namespace fuzzyq {

inline constexpr const char* kTableFormat = "fuzzyq-table";
inline constexpr int kTableFormatVersion = 3;

// A compiled model on disk (docs/FORMATS.md): dir/table.json (the problem's identity, as in a
// solution, plus layout, rows, states, bytes) and one .npy file per array, so that changing gamma
// or delta re-solves without calling the model again. `extra_json` (a JSON object's text) is merged
// into table.json. The directory is replaced as a whole (replace_directory, atomic_file.hpp); an
// existing `dir` must be empty or a table.
void write_table(const std::filesystem::path& dir, const Problem& problem,
                 const CompiledModel& model, std::string_view extra_json = "{}");

// The same files written into an existing directory (table.json last), for composing artifacts.
void write_table_files(const std::filesystem::path& dir, const Problem& problem,
                       const CompiledModel& model, std::string_view extra_json = "{}");

// Reads a table written by write_table for `problem`; std::invalid_argument naming the file when
// it belongs to another problem, another format version, or is damaged (the arrays are validated
// again by the table's constructor).
[[nodiscard]] CompiledModel read_table(const std::filesystem::path& dir, const Problem& problem);

}  // namespace fuzzyq

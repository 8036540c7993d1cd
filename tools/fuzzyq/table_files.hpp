// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>

#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/problem.hpp"

namespace fuzzyq::cli {

// A compiled model on disk (docs/FORMATS.md): DIR/table.json (the problem's identity, as in a
// solution, plus layout, rows, bytes) and one .npy file per array.
void write_table(const std::filesystem::path& dir, const Problem& problem, const std::string& grid,
                 const CompiledModel& model, double compile_seconds);

// Reads a table written by write_table for `problem`; UsageError naming the file when it belongs to
// another problem, another format version, or is damaged (the arrays are validated again).
[[nodiscard]] CompiledModel read_table(const std::filesystem::path& dir, const Problem& problem,
                                       const std::string& grid);

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string_view>

#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/problem.hpp"
#include "fuzzyq/verification.hpp"

namespace fuzzyq {

inline constexpr const char* kTableFormat = "fuzzyq-table";
// 4: each array's checksum is XXH3 64 (`xxh3`), not FNV-1a, whose byte at a time took as long as
// the read. An older table is refused; compiling again writes this version.
inline constexpr int kTableFormatVersion = 4;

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
// again by the table's constructor). Its checksums stop accidents only, so its rows are then
// recompiled from the model and compared bitwise (verification.hpp): `check_rows` of them (by
// default table_sample_rows: 1,000 or 1%, every row of a small table; 0: every row), at places
// drawn afresh each time (`verdict`, when given, receives what was checked). fuzzyq::InputError
// names the first row that is not the model's.
[[nodiscard]] CompiledModel read_table(const std::filesystem::path& dir, const Problem& problem,
                                       std::optional<std::size_t> check_rows = std::nullopt,
                                       int threads = 0, TableVerdict* verdict = nullptr);

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

// The planner's wisdom (fuzzyq/plan_wisdom.hpp) in a file, so that repeated solves on one machine
// skip the trials: `fuzzyq solve --wisdom FILE`, fuzzyq.solve(..., wisdom=FILE). The format is in
// docs/FORMATS.md.
#include <filesystem>

namespace fuzzyq {

inline constexpr const char* kWisdomFormat = "fuzzyq-plan-wisdom";
inline constexpr int kWisdomFormatVersion = 1;

// Merges the file's entries into the process's wisdom. A file that does not exist holds none; one
// that is not a wisdom file, or names a body no planner has, is refused with InputError naming
// the file and the entry; IoError when it cannot be read.
void read_plan_wisdom(const std::filesystem::path& file);

// Writes the process's wisdom, merged over what the file holds by then (another solve's entries
// are kept), atomically: a reader sees the old file or the new one.
void write_plan_wisdom(const std::filesystem::path& file);

}  // namespace fuzzyq

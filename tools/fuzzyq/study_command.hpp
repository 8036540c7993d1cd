// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

namespace fuzzyq::cli {

// `fuzzyq study consistency`: the paper's consistency question measured on a sequence of grids
// against a fine reference (fuzzyq/consistency_study.hpp); JSON and CSV.
void add_study_command(CLI::App& app);

}  // namespace fuzzyq::cli

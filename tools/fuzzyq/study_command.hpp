// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

namespace fuzzyq::cli {

// `fuzzyq study consistency`: the paper's consistency question measured on a sequence of grids
// against a fine reference (fuzzyq/consistency_study.hpp); JSON and CSV.
// `fuzzyq study refine`: centres chosen for an accuracy against uniform grids
// (fuzzyq/refinement_study.hpp).
void add_study_command(CLI::App& app);
void add_refine_study(CLI::App& study);

}  // namespace fuzzyq::cli

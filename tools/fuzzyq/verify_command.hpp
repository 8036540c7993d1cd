// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

namespace fuzzyq::cli {

// `fuzzyq verify --solution DIR`: a saved solution checked against what can be recomputed
// (fuzzyq/solution_verification.hpp): its table's rows against the model (every row unless
// --table-rows says fewer), every variant's theta against one sweep under its recorded gamma. The
// verdict as JSON on stdout (and --out); status 3 when a recorded value is proved false.
void add_verify_command(CLI::App& app);

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

namespace fuzzyq::cli {

// `fuzzyq evaluate`: the discounted return of the crisp and the interpolated policy from a grid or
// a list of starts, with a horizon set by the required precision; JSON and CSV.
void add_evaluate_command(CLI::App& app);

}  // namespace fuzzyq::cli

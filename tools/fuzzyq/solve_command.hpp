// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

namespace fuzzyq::cli {

// `fuzzyq solve`: compile a shipped problem, run the parallel and/or serial solver, print them side
// by side, and write results.json and theta-<variant>.npy to --out.
void add_solve_command(CLI::App& app);

}  // namespace fuzzyq::cli

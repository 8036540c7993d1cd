// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

namespace fuzzyq::cli {

// `fuzzyq simulate`: run a policy from a saved theta on the true dynamics from given initial states
// and write the trajectories as CSV (to --out, or stdout).
void add_simulate_command(CLI::App& app);

}  // namespace fuzzyq::cli

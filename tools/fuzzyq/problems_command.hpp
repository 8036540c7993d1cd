// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

namespace fuzzyq::cli {

// `fuzzyq problems`: the built-in problems with their descriptions, solver defaults and
// parameters (what a problem file's [model.parameters] may set).
void add_problems_command(CLI::App& app);

}  // namespace fuzzyq::cli

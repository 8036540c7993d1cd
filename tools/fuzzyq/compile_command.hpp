// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

namespace fuzzyq::cli {

// `fuzzyq compile`: compile a problem and write its transition table as .npy arrays plus
// table.json (docs/FORMATS.md), for use outside libfuzzyq, e.g. by bench/scipy_baseline.py.
void add_compile_command(CLI::App& app);

}  // namespace fuzzyq::cli

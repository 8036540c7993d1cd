// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

namespace fuzzyq::cli {

// `fuzzyq plot`: computes what the paper's figures show from a saved solution (partition degrees,
// the policy on the slice the model draws itself on, its background field, trajectories,
// convergence), writes it to OUT/plot-data.json, and draws it with tools/plot.py (matplotlib) as
// PNG and SVG.
void add_plot_command(CLI::App& app);

}  // namespace fuzzyq::cli

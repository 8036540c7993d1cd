// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq {

// What the figures of a solution show. Every unset field takes the model's own Drawing
// (Model::drawing), so a model that says nothing is drawn on its first two state components
// through the middle of its bounds.
struct FigureOptions {
  // Policy samples per axis of the slice: the interpolated policy's boundaries show only when
  // this is well above the centers per axis (101 against the pendulum's 21).
  std::size_t samples = 101;
  std::optional<std::size_t> x_axis, y_axis;  // the state components on the slice's axes
  std::vector<double> at;  // the state the slice passes through (a full state); empty: the model's
  std::vector<std::vector<double>> starts;  // trajectory starts; empty: the model's
  double seconds = 0.0;                     // trajectory length; 0: the model's
  double gamma = 0.98;                      // the discount of the trajectories' returns
  std::string variant;                      // which theta this is, for the titles; may be empty
};

// The data behind a solution's figures (plot-data.json, docs/FORMATS.md), as JSON text: the
// partition's membership degrees, the interpolated and crisp policies on the slice, trajectories
// of the interpolated policy, and the convergence of each result in `results` (which may be
// empty). `theta` is states x actions, row-major. std::invalid_argument names the option that is
// out of range (an axis beyond the state, a start of the wrong size, more than 1e6 steps).
[[nodiscard]] std::string figure_data(const Problem& problem, std::span<const double> theta,
                                      const std::vector<SolveResult>& results,
                                      const FigureOptions& options);
// About the bytes figure_data needs (its text is held whole twice), to refuse it before it starts.
[[nodiscard]] std::size_t figure_data_bytes(const Problem& problem, const FigureOptions& options);

// How the figures are drawn: by tools/plot.py (installed as share/fuzzyq/plot.py) under a Python
// with numpy and matplotlib.
struct DrawOptions {
  // The interpreter: a name looked up on PATH, or a path. Empty: PATH's python3 (a venv's or
  // conda's) when it has numpy and matplotlib, else /usr/bin/python3.
  std::string python;
  std::filesystem::path script;  // empty: find_plot_script()
  std::string formats = "png,svg";
  // Set by resolve_drawing: python and script are the ones it found able to draw.
  bool resolved = false;
};

// The formats checked, the script found and an interpreter that runs it with numpy and matplotlib
// chosen (plot.py --check), so that a command refuses a drawing before its work rather than after;
// draw_figures does the same unless given options this returned. std::invalid_argument for a bad
// format; IoError saying what is missing otherwise.
[[nodiscard]] DrawOptions resolve_drawing(const DrawOptions& options);

// The drawing script: `given` when not empty, else $FUZZYQ_PLOT_SCRIPT, else the first that exists
// of share/fuzzyq/plot.py beside the running program (../share/fuzzyq from its directory), the
// source tree's tools/plot.py (for a program of the build tree only) and the installed one (under
// the prefix the library was configured with). IoError listing where it looked when none exists.
[[nodiscard]] std::filesystem::path find_plot_script(const std::filesystem::path& given = {});

// A comma-separated list of png, svg, pdf, eps and ps; std::invalid_argument naming the first
// other, before any drawing starts.
void check_formats(const std::string& formats);

// Writes `data` (figure_data's text) as out/plot-data.json and draws the figures beside it. The
// directory is one artifact: drawn into a temporary sibling that replaces `out` only when the
// script succeeded. IoError saying what is missing when the interpreter cannot be run or lacks
// numpy or matplotlib, or when the script fails.
void draw_figures(const std::filesystem::path& out, const std::string& data,
                  const DrawOptions& options = {});

}  // namespace fuzzyq

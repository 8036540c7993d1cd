// SPDX-License-Identifier: MIT
#include "plot_command.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "cli_parse.hpp"
#include "fuzzyq/figures.hpp"
#include "policy_source.hpp"

namespace fuzzyq::cli {

namespace {

struct PlotArgs {
  std::filesystem::path solution;
  std::string variant;
  std::filesystem::path out;  // default: SOLUTION/figures
  std::vector<std::string> x0;
  std::string axes;  // "i,j" or "name,name"; empty: the model's
  std::string at;    // a full state; empty: the model's
  std::size_t samples = 101;
  double seconds = 0.0;  // 0: the model's drawing says
  std::string formats = "png,svg";
  std::string python;      // empty: the library's choice (DrawOptions::python)
  std::string script;      // default: found by fuzzyq::find_plot_script
  std::string max_memory;  // empty: the memory available
};

// A state component by index or by name.
std::size_t state_axis(const std::string& text, const Model& model) {
  const auto names = model.state_names();
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (text == names[k] || text == std::to_string(k)) return k;
  }
  throw UsageError(
      fmt::format("--axes: '{}' is not a state component of model '{}' (0 to {}, or "
                  "one of: {})",
                  text, model.name(), names.size() - 1, fmt::join(names, ", ")));
}

void run_plot(const PlotArgs& args) {
  DrawOptions draw;
  draw.python = args.python;
  draw.script = args.script;
  draw.formats = args.formats;
  try {
    draw = resolve_drawing(draw);  // a drawing that cannot run is refused before the work
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("--{}", e.what()));
  }
  const std::filesystem::path out = args.out.empty() ? args.solution / "figures" : args.out;
  check_output_dir(out, "--out", "plot-data.json");  // before the work, not after
  PolicySourceArgs src;
  src.solution = args.solution;
  src.variant = args.variant;
  const PolicySource source = load_policy_source(src);
  const Problem& p = source.definition.problem;
  const Model& model = *p.model;
  FigureOptions fo;
  fo.samples = args.samples;
  fo.seconds = args.seconds;
  fo.gamma = source.definition.options.gamma;
  fo.variant = source.solution ? std::string(to_string(source.solution->result().variant)) : "";
  for (const std::string& text : args.x0) fo.starts.push_back(parse_state(text, "--x0", p));
  if (!args.at.empty()) fo.at = parse_state(args.at, "--at", p);
  if (!args.axes.empty()) {
    const auto comma = args.axes.find(',');
    if (comma == std::string::npos)
      throw UsageError(fmt::format("--axes '{}': give two state components, i,j", args.axes));
    fo.x_axis = state_axis(args.axes.substr(0, comma), model);
    fo.y_axis = state_axis(args.axes.substr(comma + 1), model);
  }
  std::size_t bytes = 0;
  try {
    bytes = figure_data_bytes(p, fo);
  } catch (const std::invalid_argument& e) {
    throw_for_flag(e, {{"samples", "--samples"}, {"seconds", "--seconds"}});
  }
  check_memory(bytes, fmt::format("{0} x {0} policy samples and the trajectories", fo.samples),
               args.max_memory);
  const std::string data = figure_data(p, source.theta, source.solution->results, fo);
  draw_figures(out, data, draw);
}

}  // namespace

void add_plot_command(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand("plot", "Draw the paper's figures from a saved solution");
  cmd->add_option("--solution", args->solution, "Directory written by fuzzyq solve")->required();
  cmd->add_option("--variant", args->variant,
                  "Which variant's theta (parallel, serial, parallel-self, ...; default: serial "
                  "when the solution has it, else its first)");
  cmd->add_option("--out", args->out, "Directory for the figures (default SOLUTION/figures)");
  cmd->add_option("--axes", args->axes,
                  "The two state components of the policy's slice, by index or name (default: "
                  "the model's)");
  cmd->add_option("--at", args->at,
                  "The state the slice passes through, every component comma-separated: the "
                  "values held fixed off the axes (default: the model's)");
  cmd->add_option("--x0", args->x0,
                  "Trajectory starts, components comma-separated (default: the model's own)");
  cmd->add_option("--samples", args->samples,
                  "Policy samples per axis of the slice (well above the centers per axis, so "
                  "that the interpolated policy's boundaries show)")
      ->capture_default_str();
  cmd->add_option("--seconds", args->seconds, "Trajectory length (default: the model's own)");
  cmd->add_option("--formats", args->formats, "Comma-separated: png, svg, pdf")
      ->capture_default_str();
  cmd->add_option("--python", args->python,
                  "Interpreter with numpy and matplotlib, a name on PATH or a path (default: "
                  "PATH's python3 when it has them, else /usr/bin/python3)");
  cmd->add_option(
      "--script", args->script,
      "The drawing script (default: $FUZZYQ_PLOT_SCRIPT, else share/fuzzyq/plot.py "
      "beside the program, the source tree's tools/plot.py for a program of the build tree, "
      "else the installed one)");
  cmd->add_option("--max-memory", args->max_memory,
                  "Refuse figure data larger than this (8G, 512M; default: the memory available)");
  cmd->callback([args] { run_plot(*args); });
}

}  // namespace fuzzyq::cli

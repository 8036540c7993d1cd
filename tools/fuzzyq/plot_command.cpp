// SPDX-License-Identifier: MIT
#include "plot_command.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include "cli_parse.hpp"
#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/simulation.hpp"
#include "policy_source.hpp"
#include "results_json.hpp"

#ifndef FUZZYQ_PLOT_SCRIPT
#define FUZZYQ_PLOT_SCRIPT "tools/plot.py"
#endif

namespace fuzzyq::cli {

namespace {

struct PlotArgs {
  std::filesystem::path solution;
  std::string variant;
  std::filesystem::path out;  // default: SOLUTION/figures
  std::vector<std::string> x0;
  std::size_t samples = 21;
  double seconds = 0.0;  // 0: the model's drawing says
  std::string formats = "png,svg";
  std::string python = "/usr/bin/python3";
  std::string script;      // default: $FUZZYQ_PLOT_SCRIPT, else the source tree's tools/plot.py
  std::string max_memory;  // empty: the memory available
};

std::vector<double> evenly(double a, double b, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1);
  return v;
}

// The degrees of dimension k's sets on a line over its domain (one period for a periodic one).
nlohmann::json degrees_json(const TriangularPartition& d, const std::string& name) {
  const double lo = d.centers().front();
  const double hi = d.is_periodic() ? lo + d.period() : d.centers().back();
  const auto xs = evenly(lo, hi, 201);
  nlohmann::json sets = nlohmann::json::array();
  for (std::size_t i = 0; i < d.size(); ++i) {
    std::vector<double> deg;
    for (double x : xs) deg.push_back(d.degree(i, x));
    sets.push_back(deg);
  }
  return {{"name", name},
          {"centers", d.centers()},
          {"periodic", d.is_periodic()},
          {"x", xs},
          {"degrees", sets}};
}

// Fig. 1: the 1-D partitions of the two adjacent dimensions with the fewest product sets, and the
// product sets themselves as surfaces when there are few enough to see.
nlohmann::json partition_json(const Problem& p) {
  const auto names = p.model->state_names();
  nlohmann::json out = {{"dims", nlohmann::json::array()}, {"surfaces", nlohmann::json::array()}};
  if (p.partition.dims() == 1) {
    out["dims"].push_back(degrees_json(p.partition.dim(0), names[0]));
    return out;
  }
  std::size_t k = 0;
  for (std::size_t j = 1; j + 1 < p.partition.dims(); ++j) {
    const auto size = [&](std::size_t i) {
      return p.partition.dim(i).size() * p.partition.dim(i + 1).size();
    };
    if (size(j) < size(k)) k = j;
  }
  const TriangularPartition& a = p.partition.dim(k);
  const TriangularPartition& b = p.partition.dim(k + 1);
  out["dims"].push_back(degrees_json(a, names[k]));
  out["dims"].push_back(degrees_json(b, names[k + 1]));
  if (a.size() * b.size() > 36) return out;
  const auto gx = evenly(a.centers().front(), a.centers().back(), 41);
  const auto gy = evenly(b.centers().front(), b.centers().back(), 41);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      std::vector<std::vector<double>> z(gy.size(), std::vector<double>(gx.size()));
      for (std::size_t r = 0; r < gy.size(); ++r) {
        for (std::size_t c = 0; c < gx.size(); ++c)
          z[r][c] = a.degree(i, gx[c]) * b.degree(j, gy[r]);
      }
      out["surfaces"].push_back(z);
    }
  }
  out["grid_x"] = gx;
  out["grid_y"] = gy;
  return out;
}

void run_plot(const PlotArgs& args) {
  if (args.samples < 2 || args.samples > 1000)
    throw UsageError(fmt::format("--samples {} must be between 2 and 1000", args.samples));
  if (args.seconds < 0.0 || !std::isfinite(args.seconds))
    throw UsageError(fmt::format("--seconds {} must be a positive number", args.seconds));
  const std::filesystem::path out = args.out.empty() ? args.solution / "figures" : args.out;
  check_output_dir(out, "--out", "plot-data.json");  // before the work, not after
  PolicySourceArgs src;
  src.solution = args.solution;
  src.variant = args.variant;
  const PolicySource source = load_policy_source(src);
  const Problem& p = source.definition.problem;
  const Model& model = *p.model;
  const std::size_t d = model.state_dim();
  const Box box = model.state_bounds();
  Drawing drawing = model.drawing();
  if (d == 1) drawing.x_axis = drawing.y_axis = 0;  // a line, not a plane
  if (drawing.x_axis >= d || drawing.y_axis >= d || (d > 1 && drawing.x_axis == drawing.y_axis)) {
    throw std::logic_error(fmt::format("model '{}' draws itself on state axes {} and {}",
                                       model.name(), drawing.x_axis, drawing.y_axis));
  }
  if (drawing.slice.empty()) {
    for (std::size_t k = 0; k < d; ++k)
      drawing.slice.push_back(0.5 * (box.lower[k] + box.upper[k]));
  }
  const std::size_t ax = drawing.x_axis, ay = d > 1 ? drawing.y_axis : drawing.x_axis;
  std::vector<std::vector<double>> starts;
  for (const std::string& text : args.x0) starts.push_back(parse_numbers(text, "--x0", d));
  if (starts.empty()) starts = drawing.starts;
  if (starts.empty()) {
    for (double a : {box.lower[ax], box.upper[ax]}) {
      for (double b : {box.lower[ay], box.upper[ay]}) {
        std::vector<double> x = drawing.slice;
        x[ay] = b;
        x[ax] = a;
        starts.push_back(x);
      }
    }
  }
  const double seconds = args.seconds > 0.0    ? args.seconds
                         : drawing.seconds > 0 ? drawing.seconds
                                               : 100.0 * model.sample_time();
  const auto steps = static_cast<std::size_t>(std::llround(seconds / model.sample_time()));
  if (steps > 1000000) {
    throw UsageError(fmt::format("--seconds {} is {} steps of {} s; at most 1e6 are drawn", seconds,
                                 steps, model.sample_time()));
  }
  // The figure data is held whole as JSON, then as its text: nlohmann takes about 400 bytes per
  // sample or center object (three keys and an array) and 24 per number in an array, for the
  // policy samples, the 101 x 101 background and every trajectory's states, actions and rewards.
  const std::size_t numbers_per_step = d + model.action_dim() + 1;
  const std::size_t json_bytes =
      2 * (400 * (args.samples * args.samples + p.partition.size()) + 24 * 101 * 101 +
           24 * starts.size() * (steps + 1) * numbers_per_step);
  check_memory(json_bytes,
               fmt::format("{0} x {0} policy samples, {1} trajectories of {2} steps", args.samples,
                           starts.size(), steps),
               args.max_memory);

  const InterpolatedPolicy interp(p, source.theta);
  const GreedyPolicy crisp(p, source.theta);
  std::vector<double> u(model.action_dim());

  // Fig. 2/3 left: the policy on the slice, on sample points and at the centers.
  nlohmann::json samples = nlohmann::json::array();
  // On a 1-D model the slice is the line itself: one value along y.
  const auto xs = evenly(box.lower[ax], box.upper[ax], args.samples);
  const auto ys =
      d == 1 ? std::vector<double>{0.0} : evenly(box.lower[ay], box.upper[ay], args.samples);
  const auto center_ys = d == 1 ? std::vector<double>{0.0} : p.partition.dim(ay).centers();
  const auto on_slice = [&](double a, double b) {
    std::vector<double> x = drawing.slice;
    x[ax] = a;
    if (d > 1) x[ay] = b;
    return x;
  };
  for (double a : xs) {
    for (double b : ys) {
      interp.act(on_slice(a, b), u);
      samples.push_back({{"x", a}, {"y", b}, {"u", u}});
    }
  }
  nlohmann::json centers = nlohmann::json::array();
  for (double a : p.partition.dim(ax).centers()) {
    for (double b : center_ys) {
      crisp.act(on_slice(a, b), u);
      centers.push_back({{"x", a}, {"y", b}, {"u", u}});
    }
  }
  nlohmann::json background = nullptr;
  if (!drawing.background_label.empty()) {
    const auto gx = evenly(box.lower[ax], box.upper[ax], 101);
    const auto gy = evenly(box.lower[ay], box.upper[ay], 101);
    std::vector<std::vector<double>> f(gy.size(), std::vector<double>(gx.size()));
    for (std::size_t r = 0; r < gy.size(); ++r) {
      for (std::size_t c = 0; c < gx.size(); ++c)
        f[r][c] = model.background(on_slice(gx[c], gy[r]));
    }
    background = {{"label", drawing.background_label}, {"x", gx}, {"y", gy}, {"values", f}};
  }

  // Fig. 2/3 right: trajectories of the interpolated policy, and their time series.
  nlohmann::json trajectories = nlohmann::json::array();
  for (const auto& x0 : starts) {
    const Trajectory t = simulate(model, interp, x0, steps, source.definition.options.gamma);
    std::vector<std::vector<double>> states, actions;
    for (std::size_t k = 0; k <= t.steps(); ++k)
      states.emplace_back(t.states.begin() + static_cast<long>(k * d),
                          t.states.begin() + static_cast<long>((k + 1) * d));
    for (std::size_t k = 0; k < t.steps(); ++k)
      actions.emplace_back(t.actions.begin() + static_cast<long>(k * t.action_dim),
                           t.actions.begin() + static_cast<long>((k + 1) * t.action_dim));
    trajectories.push_back({{"states", states},
                            {"actions", actions},
                            {"rewards", t.rewards},
                            {"return", t.discounted_return},
                            {"terminated", t.terminated}});
  }

  nlohmann::json convergence = nlohmann::json::object();
  for (const SolveResult& r : source.solution->results) {
    convergence[std::string(to_string(r.variant))] = {
        {"deltas", r.deltas}, {"bound", r.error_bound()}, {"delta", r.options.delta}};
  }
  const auto label = [](const std::string& name, const std::string& unit) {
    return unit.empty() ? name : fmt::format("{} [{}]", name, unit);
  };
  std::vector<std::string> state_labels, action_labels;
  for (std::size_t k = 0; k < d; ++k)
    state_labels.push_back(label(model.state_names()[k], model.state_units()[k]));
  for (std::size_t k = 0; k < model.action_dim(); ++k)
    action_labels.push_back(label(model.action_names()[k], model.action_units()[k]));
  const nlohmann::json data = {
      {"problem", p.name},
      {"variant_plotted", args.variant.empty() ? "default" : args.variant},
      {"gamma", source.definition.options.gamma},
      {"delta", source.definition.options.delta},
      {"state_labels", state_labels},
      {"action_labels", action_labels},
      {"sample_time", model.sample_time()},
      {"partition", partition_json(p)},
      {"slice",
       {{"x_axis", ax},
        {"y_axis", ay},
        {"at", drawing.slice},
        {"samples", samples},
        {"centers", centers},
        {"background", background},
        {"bounds", {box.lower[ax], box.upper[ax], box.lower[ay], box.upper[ay]}}}},
      {"trajectories", trajectories},
      {"convergence", convergence}};
  // The figures directory is one artifact: drawn into a temporary sibling and exchanged with the
  // old one only when the script succeeded, so a failed drawing leaves the old figures whole.
  const char* env = std::getenv("FUZZYQ_PLOT_SCRIPT");
  const std::string script = !args.script.empty() ? args.script : env ? env : FUZZYQ_PLOT_SCRIPT;
  replace_directory(
      out,
      [](const std::filesystem::path& dir) {
        return std::filesystem::exists(dir / "plot-data.json");
      },
      [&](const std::filesystem::path& tmp) {
        const auto data_file = tmp / "plot-data.json";
        write_json(data_file, data);
        const std::string cmd = fmt::format("'{}' '{}' '{}' '{}' --formats '{}'", args.python,
                                            script, data_file.string(), tmp.string(), args.formats);
        spdlog::info("drawing: {}", cmd);
        const int status = std::system(cmd.c_str());
        if (status != 0) {
          throw std::runtime_error(
              fmt::format("the plot script failed (status {}): {}", status, cmd));
        }
      });
  spdlog::info("figures in {}", out.string());
}

}  // namespace

void add_plot_command(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand("plot", "Draw the paper's figures from a saved solution");
  cmd->add_option("--solution", args->solution, "Directory written by fuzzyq solve")->required();
  cmd->add_option("--variant", args->variant, "Which theta: parallel or serial (default serial)");
  cmd->add_option("--out", args->out, "Directory for the figures (default SOLUTION/figures)");
  cmd->add_option("--x0", args->x0,
                  "Trajectory starts, components comma-separated (default: the model's own)");
  cmd->add_option("--samples", args->samples, "Policy samples per axis of the slice")
      ->capture_default_str();
  cmd->add_option("--seconds", args->seconds, "Trajectory length (default: the model's own)");
  cmd->add_option("--formats", args->formats, "Comma-separated: png, svg, pdf")
      ->capture_default_str();
  cmd->add_option("--python", args->python, "Interpreter with matplotlib")->capture_default_str();
  cmd->add_option("--script", args->script, "The drawing script (default tools/plot.py)");
  cmd->add_option("--max-memory", args->max_memory,
                  "Refuse figure data larger than this (8G, 512M; default: the memory available)");
  cmd->callback([args] { run_plot(*args); });
}

}  // namespace fuzzyq::cli

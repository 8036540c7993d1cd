// SPDX-License-Identifier: MIT
#include "plot_command.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include "cli_parse.hpp"
#include "fuzzyq/navigation.hpp"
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
  double seconds = 15.0;
  std::string formats = "png,svg";
  std::string python = "/usr/bin/python3";
  std::string script;  // default: $FUZZYQ_PLOT_SCRIPT, else the source tree's tools/plot.py
};

std::vector<double> linspace(double a, double b, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1);
  return v;
}

// Fig. 1: the degrees of dimension `k`'s sets on a line, and of the product of dimensions k, k+1.
nlohmann::json partition_json(const Problem& p, std::size_t k) {
  const TriangularPartition& a = p.partition.dim(k);
  const TriangularPartition& b = p.partition.dim(k + 1);
  const auto xs = linspace(a.centers().front(), a.centers().back(), 201);
  nlohmann::json line = nlohmann::json::array();
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::vector<double> d;
    for (double x : xs) d.push_back(a.degree(i, x));
    line.push_back(d);
  }
  const auto gx = linspace(a.centers().front(), a.centers().back(), 41);
  const auto gy = linspace(b.centers().front(), b.centers().back(), 41);
  nlohmann::json surfaces = nlohmann::json::array();
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      std::vector<std::vector<double>> z(gy.size(), std::vector<double>(gx.size()));
      for (std::size_t r = 0; r < gy.size(); ++r) {
        for (std::size_t c = 0; c < gx.size(); ++c)
          z[r][c] = a.degree(i, gx[c]) * b.degree(j, gy[r]);
      }
      surfaces.push_back(z);
    }
  }
  const auto names = p.model->state_names();
  return {{"names", {names[k], names[k + 1]}},
          {"centers", {a.centers(), b.centers()}},
          {"x", xs},
          {"degrees", line},
          {"grid_x", gx},
          {"grid_y", gy},
          {"surfaces", surfaces}};
}

void run_plot(const PlotArgs& args) {
  PolicySourceArgs src;
  src.solution = args.solution;
  src.variant = args.variant;
  const PolicySource source = load_policy_source(src);
  const Problem& p = source.problem;
  if (p.partition.dims() != 4 || p.actions.dims() != 2) {
    throw UsageError("fuzzyq plot draws 4-D states with 2-D actions (the navigation problems)");
  }
  if (args.samples < 2)
    throw UsageError(fmt::format("--samples {} must be at least 2", args.samples));
  const std::filesystem::path out = args.out.empty() ? args.solution / "figures" : args.out;

  const InterpolatedPolicy interp(p, source.theta);
  const GreedyPolicy crisp(p, source.theta);
  const Box box = p.model->state_bounds();

  // Fig. 2/3 left: the slice at zero velocity, on sample points and at the centers.
  nlohmann::json samples = nlohmann::json::array();
  std::vector<double> u(2);
  for (double cx : linspace(box.lower[0], box.upper[0], args.samples)) {
    for (double cy : linspace(box.lower[1], box.upper[1], args.samples)) {
      interp.act(std::vector<double>{cx, cy, 0.0, 0.0}, u);
      samples.push_back({cx, cy, u[0], u[1]});
    }
  }
  nlohmann::json centers = nlohmann::json::array();
  for (double cx : p.partition.dim(0).centers()) {
    for (double cy : p.partition.dim(1).centers()) {
      crisp.act(std::vector<double>{cx, cy, 0.0, 0.0}, u);
      centers.push_back({cx, cy, u[0], u[1]});
    }
  }
  nlohmann::json damping = nullptr;
  if (const auto* nav = dynamic_cast<const NavigationModel*>(p.model.get())) {
    const auto gx = linspace(box.lower[0], box.upper[0], 101);
    const auto gy = linspace(box.lower[1], box.upper[1], 101);
    std::vector<std::vector<double>> b(gy.size(), std::vector<double>(gx.size()));
    for (std::size_t r = 0; r < gy.size(); ++r) {
      for (std::size_t c = 0; c < gx.size(); ++c) b[r][c] = nav->damping()(gx[c], gy[r]);
    }
    damping = {{"x", gx}, {"y", gy}, {"b", b}};
  }

  // Fig. 2/3 right: trajectories of the interpolated policy from rest.
  std::vector<std::vector<double>> starts;
  for (const std::string& text : args.x0) starts.push_back(parse_numbers(text, "--x0", 4));
  if (starts.empty()) {
    starts = {{-5, -5, 0, 0}, {-5, 5, 0, 0},  {5, -5, 0, 0}, {5, 5, 0, 0},
              {-1, 4, 0, 0},  {3, 0.5, 0, 0}, {0, -4, 0, 0}, {-3.5, -1, 0, 0}};
  }
  const auto steps = static_cast<std::size_t>(std::llround(args.seconds / p.model->sample_time()));
  nlohmann::json trajectories = nlohmann::json::array();
  for (const auto& x0 : starts) {
    const Trajectory t =
        simulate(*p.model, interp, x0, steps, source.solution.at("gamma").get<double>());
    std::vector<std::vector<double>> pos;
    for (std::size_t k = 0; k <= t.steps(); ++k)
      pos.push_back({t.states[k * 4], t.states[k * 4 + 1]});
    trajectories.push_back(pos);
  }

  nlohmann::json convergence = nlohmann::json::object();
  for (const auto& [name, v] : source.solution.at("variants").items()) {
    convergence[name] = {{"deltas", v.at("deltas")}, {"bound", v.at("bound")}};
  }
  const nlohmann::json data = {
      {"problem", p.name},
      {"variant_plotted", args.variant.empty() ? "default" : args.variant},
      {"gamma", source.solution.at("gamma")},
      {"delta", source.solution.at("delta")},
      {"partition", partition_json(p, 2)},
      {"slice",
       {{"samples", samples},
        {"centers", centers},
        {"damping", damping},
        {"bounds", {box.lower[0], box.upper[0], box.lower[1], box.upper[1]}}}},
      {"trajectories", trajectories},
      {"convergence", convergence}};
  std::filesystem::create_directories(out);
  const auto data_file = out / "plot-data.json";
  write_json(data_file, data);

  const char* env = std::getenv("FUZZYQ_PLOT_SCRIPT");
  const std::string script = !args.script.empty() ? args.script : env ? env : FUZZYQ_PLOT_SCRIPT;
  const std::string cmd = fmt::format("'{}' '{}' '{}' '{}' --formats '{}'", args.python, script,
                                      data_file.string(), out.string(), args.formats);
  spdlog::info("drawing: {}", cmd);
  const int status = std::system(cmd.c_str());
  if (status != 0) {
    throw std::runtime_error(fmt::format("the plot script failed (status {}): {}", status, cmd));
  }
  spdlog::info("figures in {}", out.string());
}

}  // namespace

void add_plot_command(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand("plot", "Draw the paper's figures from a saved solution");
  cmd->add_option("--solution", args->solution, "Directory written by fuzzyq solve")->required();
  cmd->add_option("--variant", args->variant, "Which theta: parallel or serial (default serial)");
  cmd->add_option("--out", args->out, "Directory for the figures (default SOLUTION/figures)");
  cmd->add_option("--x0", args->x0, "Trajectory starts cx,cy,vx,vy (default: corners and 4 more)");
  cmd->add_option("--samples", args->samples, "Policy arrows per axis")->capture_default_str();
  cmd->add_option("--seconds", args->seconds, "Trajectory length")->capture_default_str();
  cmd->add_option("--formats", args->formats, "Comma-separated: png, svg, pdf")
      ->capture_default_str();
  cmd->add_option("--python", args->python, "Interpreter with matplotlib")->capture_default_str();
  cmd->add_option("--script", args->script, "The drawing script (default tools/plot.py)");
  cmd->callback([args] { run_plot(*args); });
}

}  // namespace fuzzyq::cli

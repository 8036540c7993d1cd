// SPDX-License-Identifier: MIT
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "fuzzyq/figures.hpp"
#include "fuzzyq/policy.hpp"
#include "fuzzyq/simulation.hpp"

namespace fuzzyq {

namespace {

std::vector<double> evenly(double a, double b, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1);
  return v;
}

std::string label(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : fmt::format("{} [{}]", name, unit);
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
nlohmann::json partition_json(const Problem& p, const std::vector<std::string>& labels) {
  nlohmann::json out = {{"dims", nlohmann::json::array()}, {"surfaces", nlohmann::json::array()}};
  if (p.partition.dims() == 1) {
    out["dims"].push_back(degrees_json(p.partition.dim(0), labels[0]));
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
  out["dims"].push_back(degrees_json(a, labels[k]));
  out["dims"].push_back(degrees_json(b, labels[k + 1]));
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

// The options with the model's drawing filled in where they are unset, checked.
struct Resolved {
  std::size_t ax = 0, ay = 0;
  std::vector<double> at;
  std::vector<std::vector<double>> starts;
  std::size_t steps = 0;
  std::string background_label;
  bool arrows = false;
};

Resolved resolve(const Model& model, const FigureOptions& o) {
  const std::size_t d = model.state_dim();
  const Box box = model.state_bounds();
  const Drawing drawing = model.drawing();
  if (o.samples < 2 || o.samples > 1000) {
    throw std::invalid_argument(
        fmt::format("samples = {} must be between 2 and 1000 per axis", o.samples));
  }
  Resolved r;
  r.ax = o.x_axis.value_or(d == 1 ? 0 : drawing.x_axis);
  r.ay = d == 1 ? r.ax : o.y_axis.value_or(drawing.y_axis);
  if (r.ax >= d || r.ay >= d || (d > 1 && r.ax == r.ay)) {
    throw std::invalid_argument(fmt::format(
        "the slice's axes {} and {} must be two different state components of the {} of model '{}'",
        r.ax, r.ay, d, model.name()));
  }
  r.at = !o.at.empty() ? o.at : drawing.slice;
  if (r.at.empty()) {
    for (std::size_t k = 0; k < d; ++k) r.at.push_back(0.5 * (box.lower[k] + box.upper[k]));
  }
  if (r.at.size() != d) {
    throw std::invalid_argument(fmt::format(
        "the slice's state has {} components; model '{}' has {}", r.at.size(), model.name(), d));
  }
  r.starts = !o.starts.empty() ? o.starts : drawing.starts;
  // The model's own starts lie in its own plane; on another plane, the corners of that one.
  const bool own_plane = o.x_axis.value_or(drawing.x_axis) == drawing.x_axis &&
                         o.y_axis.value_or(drawing.y_axis) == drawing.y_axis && o.at.empty();
  if (o.starts.empty() && !own_plane) r.starts.clear();
  if (r.starts.empty()) {
    for (double a : {box.lower[r.ax], box.upper[r.ax]}) {
      for (double b : {box.lower[r.ay], box.upper[r.ay]}) {
        std::vector<double> x = r.at;
        x[r.ay] = b;
        x[r.ax] = a;
        r.starts.push_back(x);
      }
    }
  }
  for (std::size_t s = 0; s < r.starts.size(); ++s) {
    if (r.starts[s].size() != d) {
      throw std::invalid_argument(fmt::format("start {} has {} components; model '{}' has {}", s,
                                              r.starts[s].size(), model.name(), d));
    }
  }
  if (o.seconds < 0.0 || !std::isfinite(o.seconds))
    throw std::invalid_argument(fmt::format("seconds = {} must be a positive number", o.seconds));
  const double seconds = o.seconds > 0.0       ? o.seconds
                         : drawing.seconds > 0 ? drawing.seconds
                                               : 100.0 * model.sample_time();
  const double steps = std::round(seconds / model.sample_time());
  if (!(steps <= 1e6)) {
    throw std::invalid_argument(fmt::format("{} s is {} steps of {} s; at most 1e6 are drawn",
                                            seconds, steps, model.sample_time()));
  }
  r.steps = static_cast<std::size_t>(steps);
  r.background_label = drawing.background_label;
  r.arrows = drawing.actions_as_arrows && own_plane && model.action_dim() == 2;
  return r;
}

}  // namespace

std::size_t figure_data_bytes(const Problem& problem, const FigureOptions& options) {
  const Resolved r = resolve(*problem.model, options);
  // nlohmann takes about 400 bytes per sample or center object (three keys and an array) and 24
  // per number in an array, for the policy samples, the 101 x 101 background and every
  // trajectory's states, actions and rewards; the text is held beside the tree.
  const std::size_t per_step = problem.model->state_dim() + problem.model->action_dim() + 1;
  return 2 * (400 * (options.samples * options.samples + problem.partition.size()) +
              24 * 101 * 101 + 24 * r.starts.size() * (r.steps + 1) * per_step);
}

std::string figure_data(const Problem& p, std::span<const double> theta,
                        const std::vector<SolveResult>& results, const FigureOptions& options) {
  const Model& model = *p.model;
  const Resolved r = resolve(model, options);
  const std::size_t d = model.state_dim();
  const Box box = model.state_bounds();
  const std::vector<double> owned(theta.begin(), theta.end());
  const InterpolatedPolicy interp(p, owned);
  const GreedyPolicy crisp(p, owned);
  std::vector<double> u(model.action_dim());

  // Fig. 2/3 left: the policy on the slice, on sample points and at the centers.
  const auto on_slice = [&](double a, double b) {
    std::vector<double> x = r.at;
    x[r.ax] = a;
    if (d > 1) x[r.ay] = b;
    return x;
  };
  // On a 1-D model the slice is the line itself: one value along y.
  const auto xs = evenly(box.lower[r.ax], box.upper[r.ax], options.samples);
  const auto ys =
      d == 1 ? std::vector<double>{0.0} : evenly(box.lower[r.ay], box.upper[r.ay], options.samples);
  nlohmann::json samples = nlohmann::json::array();
  for (double a : xs) {
    for (double b : ys) {
      interp.act(on_slice(a, b), u);
      samples.push_back({{"x", a}, {"y", b}, {"u", u}});
    }
  }
  const auto center_ys = d == 1 ? std::vector<double>{0.0} : p.partition.dim(r.ay).centers();
  nlohmann::json centers = nlohmann::json::array();
  for (double a : p.partition.dim(r.ax).centers()) {
    for (double b : center_ys) {
      crisp.act(on_slice(a, b), u);
      centers.push_back({{"x", a}, {"y", b}, {"u", u}});
    }
  }
  nlohmann::json background = nullptr;
  if (!r.background_label.empty()) {
    const auto gx = evenly(box.lower[r.ax], box.upper[r.ax], 101);
    const auto gy = evenly(box.lower[r.ay], box.upper[r.ay], 101);
    std::vector<std::vector<double>> f(gy.size(), std::vector<double>(gx.size()));
    for (std::size_t i = 0; i < gy.size(); ++i) {
      for (std::size_t j = 0; j < gx.size(); ++j)
        f[i][j] = model.background(on_slice(gx[j], gy[i]));
    }
    background = {{"label", r.background_label}, {"x", gx}, {"y", gy}, {"values", f}};
  }

  // Fig. 2/3 right: trajectories of the interpolated policy, and their time series. A model with
  // disturbances runs kBandRuns times from each start (seeds run_seed(0, s * runs + k), as
  // evaluate's): the first run is the line, and the band holds each state component's 10th and
  // 90th percentiles over the runs still going at each step.
  constexpr std::size_t kBandRuns = 20;
  const bool noisy = !model.noise().empty();
  nlohmann::json trajectories = nlohmann::json::array();
  for (std::size_t s = 0; s < r.starts.size(); ++s) {
    const auto& x0 = r.starts[s];
    const Trajectory t = simulate(model, interp, x0, r.steps, options.gamma, {},
                                  noisy ? run_seed(0, s * kBandRuns) : 0);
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
    if (!noisy) continue;
    std::vector<Trajectory> runs{t};
    for (std::size_t k = 1; k < kBandRuns; ++k) {
      runs.push_back(
          simulate(model, interp, x0, r.steps, options.gamma, {}, run_seed(0, s * kBandRuns + k)));
    }
    std::vector<std::vector<double>> lower, upper;
    std::vector<double> at;
    for (std::size_t k = 0; k <= r.steps; ++k) {
      std::vector<double> lo(d), hi(d);
      bool any = false;
      for (std::size_t i = 0; i < d; ++i) {
        at.clear();
        for (const Trajectory& run : runs)
          if (k <= run.steps()) at.push_back(run.states[k * d + i]);
        if (at.empty()) break;
        any = true;
        std::sort(at.begin(), at.end());
        lo[i] = at[(at.size() - 1) / 10];
        hi[i] = at[(at.size() - 1) * 9 / 10];
      }
      if (!any) break;
      lower.push_back(lo);
      upper.push_back(hi);
    }
    double mean_return = 0.0;
    for (const Trajectory& run : runs) mean_return += run.discounted_return;
    trajectories.back()["band"] = {{"runs", kBandRuns},
                                   {"lower", lower},
                                   {"upper", upper},
                                   {"percentiles", {10, 90}},
                                   {"mean_return", mean_return / kBandRuns}};
  }

  nlohmann::json convergence = nlohmann::json::object();
  for (const SolveResult& res : results) {
    convergence[std::string(to_string(res.variant))] = {{"deltas", res.deltas},
                                                        {"bound", res.error_bound()},
                                                        {"gamma", res.options.gamma},
                                                        {"delta", res.options.delta}};
  }
  std::vector<std::string> state_labels, action_labels;
  for (std::size_t k = 0; k < d; ++k)
    state_labels.push_back(label(model.state_names()[k], model.state_units()[k]));
  for (std::size_t k = 0; k < model.action_dim(); ++k)
    action_labels.push_back(label(model.action_names()[k], model.action_units()[k]));
  // Each state component's span: a trajectory that jumps by more than half of it in one step (an
  // angle wrapping) is drawn in two pieces, not as a line across the plot.
  std::vector<double> spans;
  for (std::size_t k = 0; k < d; ++k) spans.push_back(box.upper[k] - box.lower[k]);
  const nlohmann::json data = {
      {"problem", p.name},
      {"variant_plotted", options.variant},
      {"gamma", options.gamma},
      {"delta",
       results.empty() ? nlohmann::json(nullptr) : nlohmann::json(results.front().options.delta)},
      {"state_labels", state_labels},
      {"action_labels", action_labels},
      {"state_spans", spans},
      {"sample_time", model.sample_time()},
      {"partition", partition_json(p, state_labels)},
      {"slice",
       {{"x_axis", r.ax},
        {"y_axis", r.ay},
        {"at", r.at},
        {"samples", samples},
        {"centers", centers},
        {"background", background},
        {"arrows", r.arrows},
        {"bounds", {box.lower[r.ax], box.upper[r.ax], box.lower[r.ay], box.upper[r.ay]}}}},
      {"trajectories", trajectories},
      {"convergence", convergence}};
  return data.dump();
}

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#include "fuzzyq/consistency_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "fuzzyq/evaluation.hpp"
#include "fuzzyq/policy.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/warm_start.hpp"

namespace fuzzyq {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kFraction = 0.6180339887498949;  // (sqrt(5) - 1) / 2

// The evaluation points: n per dimension, one in each of n equal cells of [c_0, c_last] (of
// [c_0, c_0 + P) on a periodic dimension) at the same irrational fraction of it (the golden
// ratio's, 0.618...), so that no point falls on a centre of any uniform grid; as the centres of a
// partition, so that interpolate_theta gives F(theta) there.
Problem evaluation_problem(const Problem& p, std::size_t n) {
  std::vector<TriangularPartition> dims;
  for (std::size_t k = 0; k < p.partition.dims(); ++k) {
    const TriangularPartition& d = p.partition.dim(k);
    const double lower = d.centers().front();
    const double upper = d.is_periodic() ? lower + d.period() : d.centers().back();
    std::vector<double> points(n);
    for (std::size_t i = 0; i < n; ++i)
      points[i] =
          lower + (upper - lower) * (static_cast<double>(i) + kFraction) / static_cast<double>(n);
    dims.emplace_back(std::move(points));
  }
  return Problem{p.name + " (evaluation points)", p.model, ProductPartition(std::move(dims)),
                 p.actions};
}

// The largest distance between adjacent centres over the dimensions, in the states' units or
// (relative) as a fraction of each dimension's extent.
double largest_spacing(const ProductPartition& part, bool relative) {
  double h = 0.0;
  for (std::size_t k = 0; k < part.dims(); ++k) {
    const TriangularPartition& d = part.dim(k);
    const auto& c = d.centers();
    const double extent = d.is_periodic() ? d.period() : c.back() - c.front();
    const double scale = relative ? extent : 1.0;
    for (std::size_t i = 1; i < c.size(); ++i) h = std::max(h, (c[i] - c[i - 1]) / scale);
    if (d.is_periodic()) h = std::max(h, (c.front() + d.period() - c.back()) / scale);
  }
  return h;
}

struct Solved {
  Problem problem;
  std::vector<double> theta;
  int sweeps = 0;
  double seconds = 0.0;
};

// The problem on n centres per dimension, solved to the certified bound from `warm` (a coarser
// solve, or none).
Solved solve_grid(const Problem& base, std::size_t n, const SolverOptions& options, Variant v,
                  const Solved* warm) {
  const auto began = Clock::now();
  Solved s{with_uniform_grid(base, std::vector<std::size_t>(base.partition.dims(), n)), {}, 0, 0};
  CompileOptions c;
  c.threads = options.threads;
  const CompiledModel table = compile_model(s.problem, c);
  const std::vector<double> start =
      warm ? interpolate_theta(warm->problem, warm->theta, s.problem) : std::vector<double>{};
  SolveResult r = solve(table, v, options, {}, start);
  if (!r.converged()) {
    throw std::runtime_error(fmt::format(
        "the solve on {} centres per dimension stopped after {} sweeps ({}) above the bound {}: "
        "raise max_iter",
        n, r.iterations, to_string(r.stop_reason), options.bound));
  }
  s.theta = std::move(r.theta);
  s.sweeps = r.iterations;
  s.seconds = std::chrono::duration<double>(Clock::now() - began).count();
  return s;
}

struct Difference {
  double max = 0.0, mean = 0.0;
};

Difference difference(const std::vector<double>& a, const std::vector<double>& b) {
  Difference d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = std::abs(a[i] - b[i]);
    d.max = std::max(d.max, e);
    d.mean += e;
  }
  d.mean /= static_cast<double>(a.size());
  return d;
}

ReturnGap gap(const PolicyEvaluation& reference, const PolicyEvaluation& h) {
  ReturnGap g;
  g.worst = -std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < h.starts.size(); ++s) {
    const double d = reference.starts[s].discounted_return - h.starts[s].discounted_return;
    g.mean += d;
    g.worst = std::max(g.worst, d);
  }
  g.mean /= static_cast<double>(h.starts.size());
  return g;
}

void check(const ConsistencyOptions& o) {
  if (o.grids.size() < 2) {
    throw std::invalid_argument(
        fmt::format("grids: {} given; a rate needs at least 2 grids", o.grids.size()));
  }
  for (std::size_t k = 0; k < o.grids.size(); ++k) {
    if (o.grids[k] < 2 || (k > 0 && o.grids[k] <= o.grids[k - 1])) {
      throw std::invalid_argument(fmt::format(
          "grids: {} centres per dimension at position {}: the grids must be increasing, from 2",
          o.grids[k], k));
    }
  }
  if (o.reference < 2 * o.grids.back()) {
    throw std::invalid_argument(fmt::format(
        "reference = {}: it must have at least twice the finest grid's {} centres per dimension "
        "(its own error must be well below the errors it measures)",
        o.reference, o.grids.back()));
  }
  if (o.eval_points < 2 || o.starts < 1) {
    throw std::invalid_argument(fmt::format(
        "eval_points = {}, starts = {}: at least 2 evaluation points and 1 start per dimension",
        o.eval_points, o.starts));
  }
}

}  // namespace

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!(x[i] > 0.0 && y[i] > 0.0)) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
    ++n;
  }
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  const double m = static_cast<double>(n);
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

ConsistencyStudy study_consistency(const Problem& problem, const SolverOptions& given,
                                   const ConsistencyOptions& o, const StudyProgress& progress) {
  check(o);
  validate(given);
  SolverOptions options = given;
  options.bound =
      o.bound > 0.0 ? o.bound : 1e-6 * problem.model->max_abs_reward() / (1.0 - given.gamma);
  options.max_iter = std::max(options.max_iter, 100000);
  const auto say = [&](const std::string& what) {
    if (progress) progress(what);
  };

  ConsistencyStudy out;
  out.problem = problem.name;
  out.gamma = options.gamma;
  out.q_scale = problem.model->max_abs_reward() / (1.0 - options.gamma);
  out.variant = o.variant;
  out.bound = options.bound;
  out.eval_points = o.eval_points;
  out.starts = o.starts;
  out.reference = o.reference;
  out.reference_coarse = (o.reference + 1) / 2;

  const Problem eval = evaluation_problem(problem, o.eval_points);
  const auto starts = grid_of_starts(problem.model->state_bounds(),
                                     std::vector<std::size_t>(problem.partition.dims(), o.starts));
  const EvaluationOptions eo{options.gamma, o.epsilon, options.threads};

  // The grids, each from the one before; then the two references from the finest.
  std::vector<Solved> solved;
  for (std::size_t n : o.grids) {
    say(fmt::format("solving {} centres per dimension", n));
    solved.push_back(
        solve_grid(problem, n, options, o.variant, solved.empty() ? nullptr : &solved.back()));
  }
  say(fmt::format("solving the references: {} and {} centres per dimension", out.reference_coarse,
                  out.reference));
  const Solved coarse =
      solve_grid(problem, out.reference_coarse, options, o.variant, &solved.back());
  const Solved reference = solve_grid(problem, out.reference, options, o.variant, &coarse);
  out.reference_sweeps = reference.sweeps;
  out.reference_seconds = reference.seconds;
  const std::vector<double> q_ref = interpolate_theta(reference.problem, reference.theta, eval);
  out.reference_error =
      difference(q_ref, interpolate_theta(coarse.problem, coarse.theta, eval)).max;

  const InterpolatedPolicy ref_interp(reference.problem, reference.theta);
  const GreedyPolicy ref_crisp(reference.problem, reference.theta);
  const PolicyEvaluation ref_i = evaluate_policy(*problem.model, ref_interp, starts, eo);
  const PolicyEvaluation ref_c = evaluate_policy(*problem.model, ref_crisp, starts, eo);
  out.horizon = ref_i.horizon;

  std::vector<double> h, e_max, e_mean, g_crisp;
  for (const Solved& s : solved) {
    say(fmt::format("measuring {} centres per dimension", s.problem.partition.dim(0).size()));
    GridAccuracy a;
    a.centers = s.problem.partition.dim(0).size();
    a.spacing = largest_spacing(s.problem.partition, false);
    a.relative_spacing = largest_spacing(s.problem.partition, true);
    a.sweeps = s.sweeps;
    a.seconds = s.seconds;
    const Difference d = difference(interpolate_theta(s.problem, s.theta, eval), q_ref);
    a.q_error_max = d.max;
    a.q_error_mean = d.mean;
    // eps <= ||Q* - I_h(Q*)||: Q_ref's values at this grid's centres, interpolated back.
    const std::vector<double> at_centres =
        interpolate_theta(reference.problem, reference.theta, s.problem);
    a.epsilon_estimate = difference(interpolate_theta(s.problem, at_centres, eval), q_ref).max;
    a.a_priori_bound = 2.0 * a.epsilon_estimate / (1.0 - options.gamma);
    const InterpolatedPolicy interp(s.problem, s.theta);
    const GreedyPolicy crisp(s.problem, s.theta);
    a.interpolated = gap(ref_i, evaluate_policy(*problem.model, interp, starts, eo));
    a.crisp = gap(ref_c, evaluate_policy(*problem.model, crisp, starts, eo));
    h.push_back(a.spacing);
    e_max.push_back(a.q_error_max);
    e_mean.push_back(a.q_error_mean);
    g_crisp.push_back(a.crisp.mean);
    out.grids.push_back(a);
  }
  out.rate_q_max = log_log_slope(h, e_max);
  out.rate_q_mean = log_log_slope(h, e_mean);
  out.rate_return_gap = log_log_slope(h, g_crisp);
  return out;
}

}  // namespace fuzzyq

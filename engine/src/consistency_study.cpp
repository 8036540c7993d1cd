// SPDX-License-Identifier: MIT
#include "fuzzyq/consistency_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "fuzzyq/evaluation.hpp"
#include "fuzzyq/policy.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/warm_start.hpp"
#include "study_grids.hpp"

namespace fuzzyq {

namespace {

using detail::difference;
using detail::Solved;

ReturnGap gap(const PolicyEvaluation& reference, const PolicyEvaluation& h) {
  ReturnGap g;
  g.worst = -std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < h.starts.size(); ++s) {
    const double d = reference.starts[s].discounted_return - h.starts[s].discounted_return;
    g.mean += d;
    g.worst = std::max(g.worst, d);
    g.mean_return += h.starts[s].discounted_return;
  }
  g.mean /= static_cast<double>(h.starts.size());
  g.mean_return /= static_cast<double>(h.starts.size());
  return g;
}

}  // namespace

void validate(const ConsistencyOptions& o, std::size_t dims) {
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
  }  // Each grid is a partition (the reference the largest, the evaluation points' too) and the
     // starts
  // are as many: checked before any of them is built.
  const auto states = [&](std::size_t n) {
    return grid_state_count(std::vector<std::size_t>(dims, n));
  };
  for (const auto& [name, n] : {std::pair<const char*, std::size_t>{"reference", o.reference},
                                {"eval_points", o.eval_points},
                                {"starts", o.starts}}) {
    if (states(n) > ProductPartition::kMaxStates) {
      throw std::invalid_argument(fmt::format(
          "{} = {}: {} per dimension in {} dimensions are more than the {} states a grid may "
          "have",
          name, n, n, dims, ProductPartition::kMaxStates));
    }
  }
}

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
  validate(o, problem.partition.dims());
  const SolverOptions options = detail::study_solver_options(problem, given, o.bound);
  const auto say = [&](const std::string& what) {
    if (progress) progress(what);
  };
  const std::size_t dims = problem.partition.dims();

  ConsistencyStudy out;
  out.problem = problem.name;
  out.gamma = options.gamma;
  out.q_scale = problem.model->max_abs_reward() / (1.0 - options.gamma);
  out.variant = o.variant;
  out.bound = options.bound;
  out.eval_points = o.eval_points;
  out.starts = o.starts;
  out.reference = o.reference;

  const Problem eval = detail::evaluation_problem(problem, o.eval_points);
  const auto starts =
      grid_of_starts(problem.model->state_bounds(), std::vector<std::size_t>(dims, o.starts));
  const EvaluationOptions eo{options.gamma, o.epsilon, options.threads};

  // The grids, each from the one before; then the two references from the finest.
  std::vector<Solved> solved;
  for (std::size_t n : o.grids) {
    say(fmt::format("solving {} centres per dimension", n));
    solved.push_back(
        detail::solve_to_bound(with_uniform_grid(problem, std::vector<std::size_t>(dims, n)),
                               options, o.variant, solved.empty() ? nullptr : &solved.back()));
  }
  say(fmt::format("solving the references: {} and {} centres per dimension", (o.reference + 1) / 2,
                  o.reference));
  const detail::Reference ref =
      detail::solve_reference(problem, o.reference, options, o.variant, eval, &solved.back());
  const Solved& reference = ref.fine;
  const std::vector<double>& q_ref = ref.q;
  out.reference_coarse = ref.coarse_centers;
  out.reference_error = ref.error;
  out.reference_error_mean = ref.error_mean;
  out.reference_sweeps = reference.sweeps;
  out.reference_seconds = reference.seconds;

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
    a.spacing = detail::largest_spacing(s.problem.partition, false);
    a.relative_spacing = detail::largest_spacing(s.problem.partition, true);
    a.sweeps = s.sweeps;
    a.seconds = s.seconds;
    const std::vector<double> q = interpolate_theta(s.problem, s.theta, eval);
    const detail::Difference d = difference(q, q_ref);
    for (const detail::Difference& da :
         detail::difference_per_action(q, q_ref, problem.actions.size())) {
      a.q_error_max_per_action.push_back(da.max);
      a.q_error_mean_per_action.push_back(da.mean);
    }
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

// SPDX-License-Identifier: MIT
#include "fuzzyq/refinement_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fuzzyq/warm_start.hpp"
#include "study_grids.hpp"

namespace fuzzyq {

RefinementStudy study_refinement(const Problem& problem, const SolverOptions& given,
                                 const RefinementStudyOptions& o,
                                 const RefinementStudyProgress& progress) {
  const auto say = [&](const std::string& what) {
    if (progress) progress(what);
  };
  validate(problem, o.refine);
  const std::size_t dims = problem.partition.dims();
  const std::size_t reference = o.reference != 0 ? o.reference : 513;
  if (o.eval_points < 2) {
    throw std::invalid_argument(
        fmt::format("eval_points = {}: at least 2 per dimension", o.eval_points));
  }
  // The refinement and the uniform grids stop on the same bound; the reference on a far tighter
  // one.
  RefineOptions ro = o.refine;
  if (!(ro.bound > 0.0)) ro.bound = 0.01 * ro.target;
  const SolverOptions options = detail::study_solver_options(problem, given, ro.bound);
  const SolverOptions reference_options = detail::study_solver_options(problem, given, 0.0);

  RefinementStudy out;
  out.problem = problem.name;
  out.gamma = options.gamma;
  out.q_scale = problem.model->max_abs_reward() / (1.0 - options.gamma);
  out.target = ro.target;
  out.eval_points = o.eval_points;
  out.reference = reference;

  const Problem eval = detail::evaluation_problem(problem, o.eval_points);
  say(fmt::format("solving the references: {} and {} centres per dimension", (reference + 1) / 2,
                  reference));
  const detail::Reference ref =
      detail::solve_reference(problem, reference, reference_options, ro.variant, eval, nullptr);
  out.reference_coarse = ref.coarse_centers;
  out.reference_error = ref.error;
  out.reference_error_mean = ref.error_mean;

  const Refinement refined = refine_centers(
      problem, options, ro,
      [&](const RefineRound& r, const Problem& grid, std::span<const double> theta) {
        const std::size_t finest = *std::max_element(r.centers.begin(), r.centers.end());
        if (2 * finest > reference) {
          throw std::invalid_argument(fmt::format(
              "reference = {}: it must have at least twice the centres per dimension of every "
              "refined grid, and round {} has {} in a dimension",
              reference, out.rounds.size() + 1, finest));
        }
        const detail::Difference e =
            detail::difference(interpolate_theta(grid, theta, eval), ref.q);
        out.rounds.push_back({r, e.max, e.mean});
        say(fmt::format("round {}: {} states, estimate {:.4g}, Q error max {:.4g}",
                        out.rounds.size(), r.states, r.estimate, e.max));
      });
  out.stop = refined.stop;
  out.reached_target = refined.reached;
  out.refine_seconds = refined.seconds();
  for (std::size_t k = 0; k < dims; ++k)
    out.centers.push_back(refined.problem.partition.dim(k).centers());
  const MeasuredRound& final_round = out.rounds.back();

  // The uniform grids: growing by about a quarter per dimension until one is as accurate as the
  // refined grid in both measures (or the cap), then the smallest as accurate in each, by
  // bisection between the last grid short of it and the first that reaches it.
  const std::size_t cap =
      o.max_uniform_states != 0 ? o.max_uniform_states : 4 * final_round.round.states;
  const auto states_of = [&](std::size_t n) {
    return static_cast<std::size_t>(std::pow(static_cast<double>(n), static_cast<double>(dims)));
  };
  const auto solve_uniform = [&](std::size_t n) -> const UniformGrid& {
    for (const UniformGrid& u : out.uniform)
      if (u.centers == n) return u;
    say(fmt::format("uniform grid of {} centres per dimension", n));
    const detail::Solved s =
        detail::solve_to_bound(with_uniform_grid(problem, std::vector<std::size_t>(dims, n)),
                               options, ro.variant, nullptr);
    const detail::Difference e =
        detail::difference(interpolate_theta(s.problem, s.theta, eval), ref.q);
    out.uniform.push_back({n, states_of(n), s.sweeps, s.seconds, e.max, e.mean});
    return out.uniform.back();
  };
  const auto max_ok = [&](const UniformGrid& u) {
    return u.q_error_max <= final_round.q_error_max;
  };
  const auto mean_ok = [&](const UniformGrid& u) {
    return u.q_error_mean <= final_round.q_error_mean;
  };
  std::size_t n = std::max<std::size_t>(2, ro.start.empty() ? 5 : ro.start.front());
  std::size_t short_max = 0, short_mean = 0, first_max = 0, first_mean = 0;
  while (states_of(n) <= cap && (first_max == 0 || first_mean == 0)) {
    const UniformGrid u = solve_uniform(n);
    if (first_max == 0) (max_ok(u) ? first_max : short_max) = n;
    if (first_mean == 0) (mean_ok(u) ? first_mean : short_mean) = n;
    n += std::max<std::size_t>(1, n / 4);
  }
  const auto smallest = [&](std::size_t lo, std::size_t hi, const auto& ok) -> Reached {
    if (hi == 0) return {};
    while (lo != 0 && hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      (ok(solve_uniform(mid)) ? hi : lo) = mid;
    }
    return {true, states_of(hi), solve_uniform(hi).seconds};
  };
  out.uniform_for_max = smallest(short_max, first_max, max_ok);
  out.uniform_for_mean = smallest(short_mean, first_mean, mean_ok);
  std::sort(out.uniform.begin(), out.uniform.end(),
            [](const UniformGrid& a, const UniformGrid& b) { return a.centers < b.centers; });
  return out;
}

}  // namespace fuzzyq

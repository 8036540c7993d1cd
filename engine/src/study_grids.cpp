// SPDX-License-Identifier: MIT
#include "study_grids.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/warm_start.hpp"

namespace fuzzyq::detail {

namespace {
constexpr double kFraction = 0.6180339887498949;  // (sqrt(5) - 1) / 2
}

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

SolverOptions study_solver_options(const Problem& problem, const SolverOptions& given,
                                   double bound) {
  validate(given);
  SolverOptions options = given;
  options.bound =
      bound > 0.0 ? bound : 1e-6 * problem.model->max_abs_reward() / (1.0 - given.gamma);
  options.max_iter = std::max(options.max_iter, 100000);
  return options;
}

Solved solve_to_bound(Problem problem, const SolverOptions& options, Variant v,
                      const Solved* warm) {
  const auto began = std::chrono::steady_clock::now();
  Solved s{std::move(problem), {}, 0, 0};
  CompileOptions c;
  c.threads = options.threads;
  const CompiledModel table = compile_model(s.problem, c);
  const std::vector<double> start =
      warm ? interpolate_theta(warm->problem, warm->theta, s.problem) : std::vector<double>{};
  SolveResult r = solve(table, v, options, {}, start);
  if (!r.converged()) {
    throw std::runtime_error(fmt::format(
        "the solve on {} states stopped after {} sweeps ({}) above the bound {}: raise max_iter",
        s.problem.partition.size(), r.iterations, to_string(r.stop_reason), options.bound));
  }
  s.theta = std::move(r.theta);
  s.sweeps = r.iterations;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  return s;
}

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

std::vector<Difference> difference_per_action(const std::vector<double>& a,
                                              const std::vector<double>& b, std::size_t actions) {
  std::vector<Difference> d(actions);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = std::abs(a[i] - b[i]);
    d[i % actions].max = std::max(d[i % actions].max, e);
    d[i % actions].mean += e;
  }
  for (Difference& x : d) x.mean /= static_cast<double>(a.size() / actions);
  return d;
}

Reference solve_reference(const Problem& problem, std::size_t n, const SolverOptions& options,
                          Variant v, const Problem& eval, const Solved* warm) {
  const std::size_t dims = problem.partition.dims();
  const std::size_t coarse_centers = (n + 1) / 2;
  const Solved coarse = solve_to_bound(
      with_uniform_grid(problem, std::vector<std::size_t>(dims, coarse_centers)), options, v, warm);
  Solved fine = solve_to_bound(with_uniform_grid(problem, std::vector<std::size_t>(dims, n)),
                               options, v, &coarse);
  std::vector<double> q = interpolate_theta(fine.problem, fine.theta, eval);
  const Difference error = difference(q, interpolate_theta(coarse.problem, coarse.theta, eval));
  return Reference{std::move(fine), coarse_centers, std::move(q), error.max, error.mean};
}

}  // namespace fuzzyq::detail

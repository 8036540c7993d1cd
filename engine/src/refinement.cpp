// SPDX-License-Identifier: MIT
#include "fuzzyq/refinement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <utility>

#include "fuzzyq/bellman_residual.hpp"
#include "study_grids.hpp"

namespace fuzzyq {

namespace {

// The midpoints of a dimension's intervals, the seam's last on a periodic one.
std::vector<double> midpoints(const TriangularPartition& d) {
  const auto& c = d.centers();
  std::vector<double> mid;
  for (std::size_t i = 0; i + 1 < c.size(); ++i) mid.push_back(0.5 * (c[i] + c[i + 1]));
  if (d.is_periodic()) mid.push_back(c.back() + 0.5 * (c.front() + d.period() - c.back()));
  return mid;
}

TriangularPartition like(const TriangularPartition& d, std::vector<double> centers) {
  return d.is_periodic() ? TriangularPartition::periodic(std::move(centers), d.period())
                         : TriangularPartition(std::move(centers));
}

std::vector<TriangularPartition> dims_of(const ProductPartition& p) {
  std::vector<TriangularPartition> dims;
  for (std::size_t k = 0; k < p.dims(); ++k) dims.push_back(p.dim(k));
  return dims;
}

struct Scores {
  std::vector<std::vector<double>> per_dim;  // [k][interval]: the score that marks
  double largest = 0.0;                      // the largest |residual| at any midpoint
};

// Each interval's largest |residual| over its hyperplane of midpoints and every action.
Scores score_intervals(const detail::Solved& s, double gamma, RefineScore score, int threads) {
  const ProductPartition& part = s.problem.partition;
  const std::size_t m = s.problem.actions.size();
  Scores out;
  for (std::size_t k = 0; k < part.dims(); ++k) {
    std::vector<TriangularPartition> dims = dims_of(part);
    // A plain partition of the midpoints: only its centres are used, as the states sampled.
    dims[k] = TriangularPartition(midpoints(part.dim(k)));
    const Problem at{s.problem.name, s.problem.model, ProductPartition(std::move(dims)),
                     s.problem.actions};
    const std::vector<double> r = bellman_residual(s.problem, s.theta, at, gamma, threads);
    const std::size_t stride = at.partition.stride(k), n = at.partition.dim(k).size();
    std::vector<double> largest(n, 0.0), mean(n, 0.0);
    for (std::size_t i = 0; i < at.partition.size(); ++i) {
      const std::size_t c = (i / stride) % n;
      for (std::size_t j = 0; j < m; ++j) {
        largest[c] = std::max(largest[c], std::abs(r[i * m + j]));
        mean[c] += std::abs(r[i * m + j]);
      }
    }
    const double per = static_cast<double>(at.partition.size() / n * m);
    for (double& v : mean) v /= per;
    out.largest = std::max(out.largest, *std::max_element(largest.begin(), largest.end()));
    out.per_dim.push_back(score == RefineScore::max ? std::move(largest) : std::move(mean));
  }
  return out;
}

std::size_t states_of(const std::vector<std::size_t>& counts) {
  return std::accumulate(counts.begin(), counts.end(), std::size_t{1}, std::multiplies<>());
}

std::vector<std::size_t> counts_of(const ProductPartition& p) {
  std::vector<std::size_t> c;
  for (std::size_t k = 0; k < p.dims(); ++k) c.push_back(p.dim(k).size());
  return c;
}

struct Candidate {
  double score;
  std::size_t dim, interval;
};

// The marked intervals' midpoints inserted, the highest scores first, while the states stay within
// the budget; the number inserted per dimension (all 0: nothing fits).
std::vector<std::size_t> insert_marked(Problem& problem, const Scores& scores, double mark,
                                       std::size_t budget) {
  const ProductPartition& part = problem.partition;
  double top = 0.0;
  for (const auto& d : scores.per_dim) top = std::max(top, *std::max_element(d.begin(), d.end()));
  std::vector<Candidate> marked;
  for (std::size_t k = 0; k < scores.per_dim.size(); ++k) {
    for (std::size_t i = 0; i < scores.per_dim[k].size(); ++i) {
      if (scores.per_dim[k][i] >= mark * top && scores.per_dim[k][i] > 0.0)
        marked.push_back({scores.per_dim[k][i], k, i});
    }
  }
  std::stable_sort(marked.begin(), marked.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  std::vector<std::size_t> counts = counts_of(part), inserted(part.dims(), 0);
  std::vector<std::vector<double>> added(part.dims());
  for (const Candidate& c : marked) {
    ++counts[c.dim];
    if (states_of(counts) > budget) {
      --counts[c.dim];
      continue;
    }
    ++inserted[c.dim];
    added[c.dim].push_back(midpoints(part.dim(c.dim))[c.interval]);
  }
  std::vector<TriangularPartition> dims = dims_of(part);
  for (std::size_t k = 0; k < dims.size(); ++k) {
    if (added[k].empty()) continue;
    std::vector<double> centers = dims[k].centers();
    centers.insert(centers.end(), added[k].begin(), added[k].end());
    std::sort(centers.begin(), centers.end());
    dims[k] = like(dims[k], std::move(centers));
  }
  problem.partition = ProductPartition(std::move(dims));
  return inserted;
}

std::size_t budget_of(const Problem& problem, const RefineOptions& o) {
  return o.max_states != 0 ? o.max_states
                           : static_cast<std::size_t>(
                                 std::pow(65.0, static_cast<double>(problem.partition.dims())));
}

}  // namespace

void validate(const Problem& problem, const RefineOptions& o) {
  const std::size_t budget = budget_of(problem, o);
  const std::size_t d = problem.partition.dims();
  if (!o.start.empty() && o.start.size() != d) {
    throw std::invalid_argument(
        fmt::format("start: {} counts for a problem of {} state dimensions", o.start.size(), d));
  }
  for (std::size_t n : o.start) {
    if (n < 3) {
      throw std::invalid_argument(fmt::format(
          "start: {} centres in a dimension; refinement starts from at least 3 (2 intervals)", n));
    }
  }
  if (!(o.target > 0.0) || !std::isfinite(o.target)) {
    throw std::invalid_argument(fmt::format("target = {}: it must be positive", o.target));
  }
  if (!(o.mark > 0.0 && o.mark <= 1.0)) {
    throw std::invalid_argument(fmt::format("mark = {}: it must be in (0, 1]", o.mark));
  }
  if (o.max_rounds < 1) {
    throw std::invalid_argument(fmt::format("max_rounds = {}: at least 1", o.max_rounds));
  }
  const std::vector<std::size_t> start = o.start.empty() ? std::vector<std::size_t>(d, 5) : o.start;
  if (states_of(start) > budget) {
    throw std::invalid_argument(
        fmt::format("max_states = {}: below the first grid's {} states", budget, states_of(start)));
  }
}

double Refinement::seconds() const {
  double s = 0.0;
  for (const RefineRound& r : rounds) s += r.seconds;
  return s;
}

Refinement refine_centers(const Problem& problem, const SolverOptions& given,
                          const RefineOptions& o, const RefineProgress& progress) {
  const std::size_t d = problem.partition.dims();
  validate(problem, o);
  const std::size_t budget = budget_of(problem, o);
  const SolverOptions options =
      detail::study_solver_options(problem, given, o.bound > 0.0 ? o.bound : 0.01 * o.target);
  Problem next =
      with_uniform_grid(problem, o.start.empty() ? std::vector<std::size_t>(d, 5) : o.start);
  Refinement out{next, {}, {}, false, {}};
  std::optional<detail::Solved> last;
  for (int round = 0;; ++round) {
    const auto began = std::chrono::steady_clock::now();
    detail::Solved s = detail::solve_to_bound(next, options, o.variant, last ? &*last : nullptr);
    const Scores scores = score_intervals(s, options.gamma, o.score, options.threads);
    RefineRound r;
    r.centers = counts_of(s.problem.partition);
    r.states = s.problem.partition.size();
    r.sweeps = s.sweeps;
    r.residual = scores.largest;
    r.estimate = scores.largest / (1.0 - options.gamma);
    last = std::move(s);
    if (r.estimate <= o.target) {
      out.reached = true;
      out.stop =
          fmt::format("the estimate {:.4g} is at most the target {:.4g}", r.estimate, o.target);
    } else if (round + 1 >= o.max_rounds) {
      out.stop = fmt::format("{} rounds, the most allowed", o.max_rounds);
    } else {
      r.inserted = insert_marked(next, scores, o.mark, budget);
      if (std::all_of(r.inserted.begin(), r.inserted.end(), [](std::size_t n) { return n == 0; }))
        out.stop = fmt::format("no marked hyperplane fits in the budget of {} states", budget);
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    out.rounds.push_back(r);
    if (progress) progress(r, last->problem, last->theta);
    if (!out.stop.empty()) break;
  }
  out.problem = last->problem;
  out.theta = std::move(last->theta);
  return out;
}

}  // namespace fuzzyq

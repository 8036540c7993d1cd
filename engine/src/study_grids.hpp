// SPDX-License-Identifier: MIT
#pragma once

// What the accuracy studies (consistency_study.cpp, refinement_study.cpp) share: the evaluation
// points, the centre spacing, a solve timed and checked, the distance between two Q-functions,
// and the reference a study measures against.
#include <cstddef>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq::detail {

// The evaluation points: n per dimension, one in each of n equal cells of [c_0, c_last] (of
// [c_0, c_0 + P) on a periodic dimension) at the same irrational fraction of it (the golden
// ratio's, 0.618...), so that no point falls on a centre of any uniform grid or of a grid refined
// by halving; as the centres of a partition, so that interpolate_theta gives F(theta) there.
[[nodiscard]] Problem evaluation_problem(const Problem& p, std::size_t n);

// The largest distance between adjacent centres over the dimensions, in the states' units or
// (relative) as a fraction of each dimension's extent.
[[nodiscard]] double largest_spacing(const ProductPartition& part, bool relative);

// The options every study solve runs with: stopped on the certified bound (`bound`, or 1e-6 of
// max_abs_reward / (1 - gamma), far below any approximation error a study measures), with room
// for the sweeps that needs.
[[nodiscard]] SolverOptions study_solver_options(const Problem& problem, const SolverOptions& given,
                                                 double bound);

struct Solved {
  Problem problem;
  std::vector<double> theta;
  int sweeps = 0;
  double seconds = 0.0;  // compile and solve, the warm start's interpolation included
};

// `problem` compiled and solved to options.bound from `warm` (a solve on other centres, or none);
// std::runtime_error when the solve stops above the bound.
[[nodiscard]] Solved solve_to_bound(Problem problem, const SolverOptions& options, Variant v,
                                    const Solved* warm);

struct Difference {
  double max = 0.0, mean = 0.0;
};
[[nodiscard]] Difference difference(const std::vector<double>& a, const std::vector<double>& b);
// The same over each action's column alone (a and b are points x actions, row-major).
[[nodiscard]] std::vector<Difference> difference_per_action(const std::vector<double>& a,
                                                            const std::vector<double>& b,
                                                            std::size_t actions);

// The reference: the problem on n centres per dimension and on (n + 1) / 2, the first warm-started
// from the second and the second from `warm`; Q_ref at the evaluation points, and the change
// between the two there (the reference's own error).
struct Reference {
  Solved fine;
  std::size_t coarse_centers = 0;
  std::vector<double> q;    // Q_ref at the evaluation points
  double error = 0.0;       // max |Q_ref - Q_ref_coarse| at the evaluation points
  double error_mean = 0.0;  // and its mean, for the mean errors it measures
};
[[nodiscard]] Reference solve_reference(const Problem& problem, std::size_t n,
                                        const SolverOptions& options, Variant v,
                                        const Problem& eval, const Solved* warm);

}  // namespace fuzzyq::detail

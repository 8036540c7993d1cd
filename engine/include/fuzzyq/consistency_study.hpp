// SPDX-License-Identifier: MIT
#pragma once

// The paper's second open question (section 7), measured: does fuzzy Q-iteration converge to the
// optimal Q-function as the distance between the centres goes to 0? The study solves a problem on
// a sequence of uniform grids (each warm-started from the one before) and compares each solution
// with a reference solved on a much finer grid of the same problem:
//  - the Q-function error, max and mean over a fixed grid of evaluation points that are not
//    centres, of |F(theta*_h)(x, u) - Q_ref(x, u)| over every action;
//  - the return gap of the greedy policies (crisp and interpolated) against the reference's, over
//    a fixed grid of starts, to the precision asked;
//  - Proposition 4's a-priori bound 2 eps / (1 - gamma), with eps estimated by the interpolation
//    error of Q_ref on the grid's centres (the interpolant of Q* is a fixed point of FP);
//  - sweeps and seconds.
// The reference's own error is estimated by the change between it and a reference on about half
// its centres per dimension, and reported beside the errors it measures.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq {

struct ConsistencyOptions {
  std::vector<std::size_t> grids;  // centres per dimension of each studied grid, increasing
  std::size_t reference = 0;       // the reference's centres per dimension, above every grid
  std::size_t eval_points = 101;   // evaluation points per dimension (cell midpoints of a grid)
  std::size_t starts = 11;         // starts per dimension for the return gaps
  double epsilon = 0.01;           // the returns' precision
  Variant variant = Variant::serial;
  // Each solve stops on the certified bound gamma delta / (1 - gamma) <= bound; 0: 1e-6 of
  // max_abs_reward / (1 - gamma), far below any approximation error the study measures.
  double bound = 0.0;
  int threads = 0;
};

struct ReturnGap {
  double mean = 0.0;         // mean over the starts of (reference return - this grid's return)
  double worst = 0.0;        // the largest of them
  double mean_return = 0.0;  // this grid's own return, mean over the starts
};

struct GridAccuracy {
  std::size_t centers = 0;  // per dimension
  double spacing = 0.0;     // the largest distance between adjacent centres, over the dimensions
  double relative_spacing = 0.0;  // the same as a fraction of each dimension's extent
  int sweeps = 0;
  double seconds = 0.0;  // compile and solve (its warm start included)
  double q_error_max = 0.0;
  double q_error_mean = 0.0;
  // The same for each action alone, in the order of problem.actions.
  std::vector<double> q_error_max_per_action, q_error_mean_per_action;
  double epsilon_estimate = 0.0;  // max |Q_ref - I_h(Q_ref)| at the evaluation points
  double a_priori_bound = 0.0;    // 2 epsilon_estimate / (1 - gamma) (Proposition 4, eq. 9)
  ReturnGap crisp, interpolated;
};

struct ConsistencyStudy {
  std::string problem;
  double gamma = 0.0;
  double q_scale =
      0.0;  // max_abs_reward / (1 - gamma): the largest |Q| can be, for relative errors
  Variant variant = Variant::serial;
  double bound = 0.0;  // each solve's certified bound
  std::size_t reference = 0, reference_coarse = 0;
  double reference_error = 0.0;       // max |Q_ref - Q_ref_coarse| at the evaluation points
  double reference_error_mean = 0.0;  // its mean there
  int reference_sweeps = 0;
  double reference_seconds = 0.0;
  std::size_t eval_points = 0, starts = 0;
  std::size_t horizon = 0;  // of the returns
  std::vector<GridAccuracy> grids;
  // Least-squares slopes of log(error) against log(spacing) over the grids: the measured rates
  // (the return gap's of the crisp policy's mean gap, the policy Proposition 4 bounds; the
  // interpolated policy acts between the discrete actions and may beat the reference's).
  double rate_q_max = 0.0, rate_q_mean = 0.0, rate_return_gap = 0.0;
};

// Progress: a line of what is being solved.
using StudyProgress = std::function<void(const std::string&)>;

// Checks `study` for a problem of `dims` state dimensions before anything is built:
// std::invalid_argument naming the option when the grids are not increasing, the reference is not
// above them, a count is below 2, or a grid of the reference, the evaluation points or the starts
// would have more states than a partition may (ProductPartition::kMaxStates).
void validate(const ConsistencyOptions& study, std::size_t dims);

// The study (validate first). std::invalid_argument as validate says.
[[nodiscard]] ConsistencyStudy study_consistency(const Problem& problem,
                                                 const SolverOptions& options,
                                                 const ConsistencyOptions& study,
                                                 const StudyProgress& progress = {});

// The least-squares slope of log(y) against log(x) over the pairs with x, y > 0 (NaN with fewer
// than two).
[[nodiscard]] double log_log_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace fuzzyq

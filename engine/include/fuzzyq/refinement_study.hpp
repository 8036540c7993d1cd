// SPDX-License-Identifier: MIT
#pragma once

// Does choosing the centres for an accuracy (refinement.hpp) pay? The study refines a problem to a
// target, measures every round's Q error against a fine uniform reference (as the consistency
// study does: max and mean of |F(theta) - Q_ref| over evaluation points that are no centres), and
// solves uniform grids of growing size, each from zero, until one is as accurate as the refined
// grid in the max and in the mean. It reports how many states each needs for the same accuracy,
// and what the refinement cost against one solve of the uniform grid that reaches it: the paper
// asks that the search not cost more than it saves.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "fuzzyq/refinement.hpp"

namespace fuzzyq {

struct RefinementStudyOptions {
  RefineOptions refine;
  std::size_t reference = 0;  // the reference's centres per dimension; 0: 513
  std::size_t eval_points = 101;
  // The uniform grids: n = refine.start's first count, then n + max(1, n / 4) ... until one
  // reaches the refined grid's max and mean errors or has more than max_uniform_states states
  // (0: 4 times the refined grid's); then, for each error, the smallest n that reaches it, by
  // bisection. They stop on the refinement's bound; the reference on 1e-6 of max|rho| / (1 -
  // gamma).
  std::size_t max_uniform_states = 0;
};

struct MeasuredRound {
  RefineRound round;
  double q_error_max = 0.0, q_error_mean = 0.0;
};

struct UniformGrid {
  std::size_t centers = 0;  // per dimension
  std::size_t states = 0;
  int sweeps = 0;
  double seconds = 0.0;  // compile and solve from zero
  double q_error_max = 0.0, q_error_mean = 0.0;
};

// The smallest uniform grid as accurate as the refined one in one measure, if any within the cap.
struct Reached {
  bool reached = false;
  std::size_t states = 0;
  double seconds = 0.0;
};

struct RefinementStudy {
  std::string problem;
  double gamma = 0.0;
  double q_scale = 0.0;  // max_abs_reward / (1 - gamma)
  double target = 0.0;
  std::string stop;  // why the refinement stopped
  bool reached_target = false;
  std::size_t reference = 0, reference_coarse = 0;
  double reference_error = 0.0, reference_error_mean = 0.0;  // as the consistency study's
  std::size_t eval_points = 0;
  std::vector<MeasuredRound> rounds;
  std::vector<std::vector<double>> centers;  // the refined grid's, per dimension
  std::vector<UniformGrid> uniform;
  double refine_seconds = 0.0;  // every round
  Reached uniform_for_max, uniform_for_mean;
};

using RefinementStudyProgress = std::function<void(const std::string&)>;

[[nodiscard]] RefinementStudy study_refinement(const Problem& problem, const SolverOptions& options,
                                               const RefinementStudyOptions& study,
                                               const RefinementStudyProgress& progress = {});

}  // namespace fuzzyq

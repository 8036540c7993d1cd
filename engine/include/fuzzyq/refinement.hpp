// SPDX-License-Identifier: MIT
#pragma once

// Centres chosen for an accuracy (the paper's section 7: "techniques able to determine for a
// given accuracy some low-complexity approximation architectures"). Starting from a coarse product
// grid, each round solves (warm-started from the round before), estimates where the approximation
// is worst, and inserts hyperplanes of centres there:
//  - the score of the interval between centres i and i+1 of dimension k is the largest |Bellman
//    residual| (bellman_residual.hpp) over the hyperplane of states x_k = (c_i + c_{i+1}) / 2, the
//    other coordinates at their centres, and every action: what the centres miss there;
//  - the estimate is the largest score over all intervals divided by (1 - gamma), the residual
//    bound on ||Q* - F(theta)|| were the largest residual over all states at those midpoints;
//  - every interval scoring at least `mark` times the largest gets its midpoint as a new
//    hyperplane, the highest scores first while the budget allows.
// Centres are only ever added, so each round's partition refines the one before.
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq {

// How an interval is scored from the residuals over its hyperplane: their largest (where the
// approximation is worst anywhere), or their mean (where a new hyperplane removes the most error:
// one bad point, a discontinuity that no centre resolves, does not claim a whole hyperplane).
enum class RefineScore { max, mean };

struct RefineOptions {
  std::vector<std::size_t> start;  // centres per dimension of the first grid; empty: 5 each
  double target = 0.0;             // stop once the estimate is at most this (in Q's units)
  std::size_t max_states = 0;      // the budget: no round exceeds it; 0: 65^d
  RefineScore score = RefineScore::max;
  double mark = 0.5;  // intervals scoring at least mark x the highest score are split
  int max_rounds = 100;
  Variant variant = Variant::serial;
  // Each solve stops on the certified bound gamma delta / (1 - gamma) <= bound; 0: 1% of the
  // target, so that the stop moves the estimate by a small part of what it is compared with.
  double bound = 0.0;
  int threads = 0;
};

struct RefineRound {
  std::vector<std::size_t> centers;  // per dimension
  std::size_t states = 0;
  int sweeps = 0;
  double residual = 0.0;              // the largest |residual| at the midpoints
  double estimate = 0.0;              // residual / (1 - gamma)
  double seconds = 0.0;               // this round's compile, solve and estimate
  std::vector<std::size_t> inserted;  // hyperplanes added after this round, per dimension
};

struct Refinement {
  Problem problem;  // the last round's centres
  std::vector<double> theta;
  std::vector<RefineRound> rounds;
  bool reached = false;                  // the last round's estimate is at most the target
  std::string stop;                      // why the refinement stopped, in words
  [[nodiscard]] double seconds() const;  // all rounds
};

// Called after each round with its record and its solution (its centres and theta), before the
// next round starts.
using RefineProgress =
    std::function<void(const RefineRound&, const Problem& problem, std::span<const double> theta)>;

// std::invalid_argument naming the option when a start count is below 3 or of the wrong length,
// the target is not positive, mark is outside (0, 1], or the first grid exceeds the budget.
void validate(const Problem& problem, const RefineOptions& refine);

// The refinement; validate()'s errors first.
[[nodiscard]] Refinement refine_centers(const Problem& problem, const SolverOptions& options,
                                        const RefineOptions& refine,
                                        const RefineProgress& progress = {});

}  // namespace fuzzyq

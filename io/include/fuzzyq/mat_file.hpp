// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq {

// A solution as a MATLAB / Octave file (MAT version 5, written with matio), in the author's
// toolbox's conventions so that its code reads it unchanged:
//   theta_<variant>   N x M, '-' in the variant's name as '_' (theta_serial, theta_parallel_self);
//                     row i is the state whose per-dimension center indices (k1, ..., kd) give
//                     i = 1 + sum_l (k_l - 1) prod_{m < l} n_m: the first dimension fastest, as
//                     the toolbox's ndi2lin; column j likewise over the action components;
//   iterations_<variant>, deltas_<variant> (1 x iterations), bound_<variant>;
//   xgrids, ugrids    1 x d and 1 x k cells of row vectors: the centers and the action values;
//   gamma, problem    the discount factor and the problem's name.
// `results` are the variants of one solve of `problem`. IoError when the file cannot be written.
void write_solution_mat(const std::filesystem::path& file, const Problem& problem,
                        const std::vector<SolveResult>& results);

}  // namespace fuzzyq

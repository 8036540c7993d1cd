// SPDX-License-Identifier: MIT
#pragma once

namespace fuzzyq {

// The settings of a solve, as a plain record (the HiGHS habit): the same names serve the command
// line and results.json. Defaults are the paper's (section 6.1).
struct SolverOptions {
  double gamma = 0.98;  // discount factor, in [0, 1)
  double delta = 0.01;  // stop when ||theta_tau - theta_tau-1||_inf <= delta; > 0
  int max_iter = 1000;  // stop after this many sweeps at the latest; >= 1
  int threads = 0;      // oneTBB threads for the parallel variant; 0: all cores
};

// Throws std::invalid_argument naming the option and its value when one is out of range.
void validate(const SolverOptions& options);

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

#include <string_view>

namespace fuzzyq {

// The order in which the serial (Gauss-Seidel) variant visits the rows. Its iteration count
// depends on it; the parallel variant's does not.
enum class SerialOrder {
  c,       // states in the library's row order (last dimension fastest), actions likewise
  matlab,  // states and actions with the first dimension fastest, as the toolbox's fuzzyqi loops
};

[[nodiscard]] std::string_view to_string(SerialOrder order) noexcept;
// "c" or "matlab"; std::invalid_argument naming the text otherwise.
[[nodiscard]] SerialOrder parse_serial_order(std::string_view text);

// The settings of a solve, as a plain record (the HiGHS habit): the same names serve the command
// line, problem files and results.json. Defaults are the paper's (section 6.1).
struct SolverOptions {
  double gamma = 0.98;  // discount factor, in [0, 1)
  double delta = 0.01;  // stop when ||theta_tau - theta_tau-1||_inf <= delta; > 0
  int max_iter = 1000;  // stop after this many sweeps at the latest; >= 1
  int threads = 0;      // oneTBB threads for the parallel variant; 0: all cores
  SerialOrder serial_order = SerialOrder::c;
  // > 0: stop instead when the certified error, the a-posteriori bound gamma delta / (1 - gamma)
  // on ||theta - theta*||_inf, is at most this (delta is then not used). 0: off.
  double bound = 0.0;
};

// Throws std::invalid_argument naming the option and its value when one is out of range.
void validate(const SolverOptions& options);

}  // namespace fuzzyq

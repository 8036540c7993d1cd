// SPDX-License-Identifier: MIT
#pragma once

#include <vector>

#include "fuzzyq/problem.hpp"

namespace fuzzyq {

// Section 6.1: uniform damping; cx and cy centers {-5, -2, -0.3, -0.1, 0, 0.1, 0.3, 2, 5}.
[[nodiscard]] Problem navigation_uniform_problem();

// Section 6.2: damping eq. (14). The paper shows these position centers only in its Fig. 3; ours
// are documented (with why) in docs/REPRODUCTION.md and listed by the two functions below.
[[nodiscard]] Problem navigation_varying_problem();

[[nodiscard]] std::vector<double> paper_position_centers();           // 6.1, cx and cy
[[nodiscard]] std::vector<double> varying_cx_centers();               // 6.2, ours
[[nodiscard]] std::vector<double> varying_cy_centers();               // 6.2, ours
[[nodiscard]] std::vector<double> paper_velocity_centers();           // {-2, 0, 2}
[[nodiscard]] std::vector<std::vector<double>> paper_force_values();  // {-1, 0, 1} x {-1, 0, 1}

}  // namespace fuzzyq

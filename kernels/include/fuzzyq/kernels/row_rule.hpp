// SPDX-License-Identifier: MIT
#pragma once

namespace fuzzyq::kernels {

// How a row's new value is formed from q_a, the interpolated values of its next state for every
// action a (q_a = sum_k w_k theta[k, a] over the row's corners k).
enum class RowRule {
  // The paper's Algorithm 1 and 2: rho + gamma max_a q_a.
  paper,
  // The row's own term solved exactly. Row (i, j) appears in its own q_j with the weight w of
  // state i among its corners; with b = q_j - w theta_ij and c = max over a != j of q_a, its new
  // value is the fixed point of t = rho + gamma max(b + w t, c):
  //   t = max((rho + gamma b) / (1 - gamma w), rho + gamma c).
  // Still a gamma-contraction with the same fixed point theta* (docs/DESIGN.md), but a rewarded
  // self-loop (w = 1) is solved in one sweep instead of converging as gamma^k.
  self,
};

}  // namespace fuzzyq::kernels

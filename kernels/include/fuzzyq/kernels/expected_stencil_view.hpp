// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <span>

#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/kernels/row_rule.hpp"
#include "fuzzyq/kernels/stencil_view.hpp"

namespace fuzzyq::kernels {

// The table of a stochastic model (the paper's footnote 4): each row r = i * actions + j stands for
// K = probability.size() samples of the disturbance, and its value is the expectation of the
// deterministic backup over them, the maximum inside it:
//   theta_next[r] = sum_s p_s (reward[q] + gamma max_j' sum_k w_k(q) theta[k * actions + j']),
//   q = s * rows() + r
// The sub-rows are node-major: sub-row s * rows() + r of `sub` is row r's sample s, encoded as a
// deterministic stencil row (a terminal sub-row gives its reward alone), so node s's sub-rows are
// a deterministic table of their own (node(s)). The expectation adds the samples in order through
// one chain of multiply-adds from 0, as the reference twins do, so every copy gives the same bits.
// Only the paper's row rule is defined here: the self rule solves a row's own term, which the
// maximum inside the expectation does not allow in closed form (the sweeps refuse it).
struct ExpectedStencilView {
  StencilView sub;                      // rows() * K sub-rows
  std::span<const double> probability;  // K > 0 entries, positive, summing to 1

  [[nodiscard]] std::size_t samples() const noexcept { return probability.size(); }
  [[nodiscard]] std::size_t rows() const noexcept {
    return probability.empty() ? 0 : sub.rows() / probability.size();
  }
  // Node s's sub-rows as a deterministic stencil of rows() rows.
  [[nodiscard]] StencilView node(std::size_t s) const noexcept {
    const std::size_t n = rows();
    StencilView v = sub;
    v.base = sub.base.subspan(s * n, n);
    v.frac = sub.frac.subspan(s * n * sub.dims, n * sub.dims);
    v.reward = sub.reward.subspan(s * n, n);
    if (!sub.terminal.empty()) v.terminal = sub.terminal.subspan(s * n, n);
    if (!sub.wrap.empty()) v.wrap = sub.wrap.subspan(s * n, n);
    return v;
  }
};

// The sweeps of jacobi_sweep.hpp and gauss_seidel_sweep.hpp over the expected rows, with the same
// meaning and guarantees (the same bits for any thread count; theta row-major, actions per state,
// except where a layout is given). The Jacobi sweep is K deterministic sweeps, one per node's
// table (node(s)) by the deterministic body of its shape and layout, whose values are added into
// theta_next as the expectation's chain adds them: every deterministic body serves it.
double jacobi_sweep(const ExpectedStencilView& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next,
                    RowRule rule = RowRule::paper);
// The same with theta (both buffers) in `layout`: split9 where preferred_theta_layout(table.sub,
// actions) says so.
double jacobi_sweep(const ExpectedStencilView& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next, ThetaLayout layout,
                    RowRule rule = RowRule::paper);
double jacobi_sweep(const ExpectedStencilView& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next, RowRange rows,
                    RowRule rule = RowRule::paper);
double gauss_seidel_sweep(const ExpectedStencilView& table, std::size_t actions, double gamma,
                          std::span<double> theta, const VisitOrder& order = {},
                          RowRule rule = RowRule::paper);
double block_gauss_seidel_sweep(const ExpectedStencilView& table, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> theta_next,
                                std::size_t blocks, RowRule rule = RowRule::paper,
                                BlockOrder order = {});

// The plain, single-threaded twins: the test oracles.
double jacobi_sweep_reference(const ExpectedStencilView& table, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> theta_next,
                              RowRule rule = RowRule::paper);
double gauss_seidel_sweep_reference(const ExpectedStencilView& table, std::size_t actions,
                                    double gamma, std::span<double> theta,
                                    const VisitOrder& order = {}, RowRule rule = RowRule::paper);
double block_gauss_seidel_sweep_reference(const ExpectedStencilView& table, std::size_t actions,
                                          double gamma, std::span<const double> theta,
                                          std::span<double> theta_next, std::size_t blocks,
                                          RowRule rule = RowRule::paper, BlockOrder order = {});

}  // namespace fuzzyq::kernels

// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzzyq/kernels/csr_view.hpp"
#include "fuzzyq/kernels/row_rule.hpp"
#include "fuzzyq/kernels/stencil_view.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"

namespace fuzzyq::kernels {

// The order in which a Gauss-Seidel sweep visits the rows: the states in `states` (each at most
// once), and within each state the actions in `actions` (each exactly once). An empty span means
// every state, or every action, in index order. The sweep's result depends on it; the engine
// builds it (SerialOrder). A `states` that holds only some states sweeps only theirs: the engine
// sweeps in slices of the order, so that a stop request is honoured between slices, and the
// slices in turn give the whole sweep's theta bitwise.
struct VisitOrder {
  std::span<const std::int32_t> states;
  std::span<const std::int32_t> actions;
};

// The order in which block Gauss-Seidel visits the states of each block (below): empty for index
// order.
using BlockOrder = std::span<const std::int32_t>;

// One sweep of serial fuzzy Q-iteration (the paper's Algorithm 2): the rows are updated in place in
// index order, so each row sees the values already updated in this sweep, including the
// lower-numbered actions of its own state. Returns the largest |change| of any entry, which is
// ||theta_tau - theta_tau-1||_inf because every entry changes exactly once per sweep. RowRule::self
// forms each row's value by the self rule instead (row_rule.hpp).
double gauss_seidel_sweep(const CsrView& table, std::size_t actions, double gamma,
                          std::span<double> theta, const VisitOrder& order = {},
                          RowRule rule = RowRule::paper);
double gauss_seidel_sweep(const CsrViewFloat& table, std::size_t actions, double gamma,
                          std::span<double> theta, const VisitOrder& order = {},
                          RowRule rule = RowRule::paper);
double gauss_seidel_sweep(const StencilView& table, std::size_t actions, double gamma,
                          std::span<double> theta, ThetaLayout layout = ThetaLayout::row_major,
                          const VisitOrder& order = {}, RowRule rule = RowRule::paper);

// One sweep of block Gauss-Seidel, a parallel serial variant: the states in `blocks` contiguous
// blocks of nearly equal size (block b: states [b N / blocks, (b + 1) N / blocks)), each swept in
// place in index order on a thread of its own, reading its own states' rows from theta_next as
// they are updated and every other state's from theta (Jacobi between the blocks). Returns
// ||theta_next - theta||_inf. The result depends on the number of blocks and on nothing else: 1
// block is the serial sweep, N blocks Jacobi across states (in place among a state's own rows).
// theta_next's contents on entry do not matter; theta and theta_next must not overlap. The
// stencil's also runs over the split9 layout. With a non-empty `order`, block b visits its states
// in the order they take at positions [b N / blocks, (b + 1) N / blocks) of it instead of index
// order: it holds every state once, each inside its own block's range (std::invalid_argument
// otherwise), so that the blocks, and the result's independence of the threads, stay the same.
double block_gauss_seidel_sweep(const CsrView& table, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> theta_next,
                                std::size_t blocks, RowRule rule = RowRule::paper,
                                BlockOrder order = {});
double block_gauss_seidel_sweep(const CsrViewFloat& table, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> theta_next,
                                std::size_t blocks, RowRule rule = RowRule::paper,
                                BlockOrder order = {});
double block_gauss_seidel_sweep(const StencilView& table, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> theta_next,
                                std::size_t blocks, ThetaLayout layout = ThetaLayout::row_major,
                                RowRule rule = RowRule::paper, BlockOrder order = {});

// The plain twins: the test oracles.
double gauss_seidel_sweep_reference(const CsrView& table, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order = {},
                                    RowRule rule = RowRule::paper);
double gauss_seidel_sweep_reference(const CsrViewFloat& table, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order = {},
                                    RowRule rule = RowRule::paper);
double gauss_seidel_sweep_reference(const StencilView& table, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order = {},
                                    RowRule rule = RowRule::paper);

double block_gauss_seidel_sweep_reference(const CsrView& table, std::size_t actions, double gamma,
                                          std::span<const double> theta,
                                          std::span<double> theta_next, std::size_t blocks,
                                          RowRule rule = RowRule::paper, BlockOrder order = {});
double block_gauss_seidel_sweep_reference(const CsrViewFloat& table, std::size_t actions,
                                          double gamma, std::span<const double> theta,
                                          std::span<double> theta_next, std::size_t blocks,
                                          RowRule rule = RowRule::paper, BlockOrder order = {});
double block_gauss_seidel_sweep_reference(const StencilView& table, std::size_t actions,
                                          double gamma, std::span<const double> theta,
                                          std::span<double> theta_next, std::size_t blocks,
                                          RowRule rule = RowRule::paper, BlockOrder order = {});

}  // namespace fuzzyq::kernels

// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <span>

#include "fuzzyq/kernels/csr_view.hpp"
#include "fuzzyq/kernels/row_rule.hpp"
#include "fuzzyq/kernels/stencil_view.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"

namespace fuzzyq::kernels {

// One sweep of parallel fuzzy Q-iteration (the paper's Algorithm 1, line 4, for every row):
//   theta_next[r] = reward[r] + gamma * max_j' sum_k weight_k * theta[col_k * actions + j']
// reading only theta (Jacobi). Returns ||theta_next - theta||_inf. Rows are split over oneTBB
// threads of the calling arena; every row is computed by the same code in the same order, so the
// result is bitwise identical for any thread count. theta and theta_next must not overlap.
// RowRule::self forms each row's value by the self rule instead (row_rule.hpp).
double jacobi_sweep(const CsrView& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next,
                    RowRule rule = RowRule::paper);
double jacobi_sweep(const CsrViewFloat& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next,
                    RowRule rule = RowRule::paper);
// The same over rows [begin, end) of the table only, returning their largest change; the other
// rows of theta_next are left as they are. theta may hold more states than the table has rows
// (the ghost states a distributed solve appends after its own). A distributed solve sweeps the
// rows that read no ghost while the ghosts are in flight, then the others.
struct RowRange {
  std::size_t begin = 0;
  std::size_t end = 0;
};
double jacobi_sweep(const CsrView& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next, RowRange rows,
                    RowRule rule = RowRule::paper);
double jacobi_sweep(const CsrViewFloat& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next, RowRange rows,
                    RowRule rule = RowRule::paper);
// The stencil sweep over rows [begin, end) only, row-major, as the CSR ones above. Its states may
// be numbered from any origin: a row's corner state s is read at theta[s * actions], and s may be
// negative (a distributed solve numbers states from its first own state and passes theta at that
// state's row of a window that holds the ghost states below it).
double jacobi_sweep(const StencilView& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next, RowRange rows,
                    RowRule rule = RowRule::paper);
// The stencil Jacobi sweeps run rows of 2 to this many actions in groups of 4 or 8 rows side by
// side, except in a lean copy (docs/DESIGN.md, the kernel surface): the planner's estimate reads
// it.
inline constexpr std::size_t kGroupedRowsMaxActions = 5;
// The stencil sweep also takes theta (both buffers) in the split9 layout, where it is fastest; see
// preferred_theta_layout().
double jacobi_sweep(const StencilView& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next,
                    ThetaLayout layout = ThetaLayout::row_major, RowRule rule = RowRule::paper);
// The split9 sweep of rows [begin, end) (whole states: multiples of 9) over a window of theta:
// both buffers hold `window_states` states in the split9 layout, and the table's state 0 is the
// window's state `offset`, so corner states below and above the table's own are read from the
// window (a distributed solve's ghosts). The same bits as the row-major sweep of the same rows.
double jacobi_sweep_split9_window(const StencilView& table, double gamma,
                                  std::span<const double> theta, std::span<double> theta_next,
                                  std::size_t window_states, std::size_t offset, RowRange rows,
                                  RowRule rule = RowRule::paper);

// The plain, single-threaded twins: the test oracles.
double jacobi_sweep_reference(const CsrView& table, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> theta_next,
                              RowRule rule = RowRule::paper);
double jacobi_sweep_reference(const CsrViewFloat& table, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> theta_next,
                              RowRule rule = RowRule::paper);
double jacobi_sweep_reference(const StencilView& table, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> theta_next,
                              RowRule rule = RowRule::paper);

}  // namespace fuzzyq::kernels

// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzzyq/kernels/expected_stencil_view.hpp"
#include "fuzzyq/kernels/row_rule.hpp"
#include "fuzzyq/kernels/stencil_view.hpp"

namespace fuzzyq::kernels {

// A stencil table's rows in cell-major order, for the Jacobi sweep: rows whose next states fall
// into the same grid cell (the same base state and wrap mask) read the same 2^d corner states, so
// they are stored together in groups of up to 8, one row per vector lane. A group's sweep forms
// its corner weights as vectors over its rows and multiplies each by its corners' theta entries
// broadcast from memory: per corner and action one 8-lane multiply-add for up to 8 rows, where the
// row-order bodies load every corner's line again for every row (docs/PERFORMANCE.md).
//
// The order is a storage choice only: each row is computed by the same operations as in the
// reference stencil sweep (its weights as products in dimension order, its sums over the corners
// in lexicographic order, its maximum over the actions in order), so the sweep's theta is bitwise
// equal to jacobi_sweep_reference's for any thread count. Gauss-Seidel keeps its row order (its
// result depends on it) and has no cell form.
struct CellTable {
  // Arrays per row hold this many entries more than there are rows (copies of the last), so that
  // a group's 8-lane loads never leave them.
  static constexpr std::size_t kPadding = 8;

  std::size_t dims = 0;
  std::size_t actions = 0;
  std::size_t rows = 0;
  std::vector<std::int64_t> strides;       // dims entries
  std::vector<std::int64_t> wrap_strides;  // dims entries, or empty
  // Per group: its cell (the lower-corner state and wrap mask, stencil_view.hpp) and its rows,
  // positions [first[g], first[g + 1]) of the arrays below (groups + 1 entries).
  std::vector<std::int64_t> base;
  std::vector<std::uint8_t> wrap;  // or empty
  std::vector<std::int64_t> first;
  // Per row, in cell-major order (rows + kPadding entries each):
  std::vector<double> frac;  // dims blocks: dimension k's fractions at k (rows + kPadding)
  std::vector<double> reward;
  std::vector<std::int64_t> row;       // the row's index in the stencil table (state * actions + j)
  std::vector<std::int32_t> action;    // its action j
  std::vector<std::uint8_t> terminal;  // 0 or 1; empty if no row is terminal

  [[nodiscard]] std::size_t groups() const noexcept { return base.size(); }
  [[nodiscard]] std::size_t count(std::size_t g) const noexcept {
    return static_cast<std::size_t>(first[g + 1] - first[g]);
  }
  [[nodiscard]] const double* fractions(std::size_t k) const noexcept {
    return frac.data() + k * (rows + kPadding);
  }
  // Rows per group on average (8 at most): the fraction of each group's work that is used.
  [[nodiscard]] double rows_per_group() const noexcept {
    return groups() == 0 ? 0.0 : static_cast<double>(rows) / static_cast<double>(groups());
  }
  // Bytes held, for memory reports.
  [[nodiscard]] std::size_t bytes() const noexcept;
  // The bytes of the cell form of `rows` rows of `dims` dimensions, for memory estimates: per row
  // its fractions, reward, row and action indices and flag, per group its cell and first row
  // (counted as one group every 4 rows: the 41 x 41 x 21 x 21 navigation grid's hold 5.1), and
  // the padding.
  [[nodiscard]] static constexpr std::size_t estimated_bytes(std::size_t rows,
                                                             std::size_t dims) noexcept {
    const std::size_t per_row =
        dims * sizeof(double) + sizeof(double) + sizeof(std::int64_t) + sizeof(std::int32_t) + 1;
    const std::size_t per_group = 2 * sizeof(std::int64_t) + 1;
    return (rows + kPadding) * per_row + (rows / 4 + 1) * per_group;
  }
};

// The cell-major form of a stencil table with `actions` actions. Groups are in the order of their
// cells (base state, then wrap mask), rows within a cell in row order; uses the calling arena's
// threads. std::invalid_argument when the rows are not a multiple of `actions` or the dimension is
// outside 1 to kMaxStencilDims.
[[nodiscard]] CellTable build_cell_table(const StencilView& table, std::size_t actions);

// One Jacobi sweep over the cell-major table, theta and theta_next row-major (they must not
// overlap); returns ||theta_next - theta||_inf. The same contract as jacobi_sweep, whose reference
// twin is this sweep's oracle too.
double jacobi_sweep(const CellTable& table, double gamma, std::span<const double> theta,
                    std::span<double> theta_next, RowRule rule = RowRule::paper);

// The cell form of a stochastic table (expected_stencil_view.hpp): each disturbance node's table
// (its sub-rows, a deterministic stencil table) in cell-major order, the probabilities beside.
// Its Jacobi sweep is each node's cell sweep, added into the expectation in node order as the
// expected stencil sweep adds them, so it gives jacobi_sweep_reference(ExpectedStencilView)'s
// bits too.
struct ExpectedCellTable {
  std::vector<CellTable> nodes;     // K node tables of the same rows
  std::vector<double> probability;  // K entries

  [[nodiscard]] std::size_t samples() const noexcept { return nodes.size(); }
  [[nodiscard]] std::size_t rows() const noexcept { return nodes.empty() ? 0 : nodes[0].rows; }
  [[nodiscard]] std::size_t groups() const noexcept;
  [[nodiscard]] double rows_per_group() const noexcept;
  [[nodiscard]] std::size_t bytes() const noexcept;
};

// Each node's cell form (as above, per node); the same refusals, and the sub-rows must be whole
// rows of the samples and actions.
[[nodiscard]] ExpectedCellTable build_cell_table(const ExpectedStencilView& table,
                                                 std::size_t actions);

// The expected Jacobi sweep over the nodes' cell forms, theta and theta_next row-major; the
// paper's rule only (the self rule is refused, as for every stochastic sweep).
double jacobi_sweep(const ExpectedCellTable& table, double gamma, std::span<const double> theta,
                    std::span<double> theta_next, RowRule rule = RowRule::paper);

// Whether the cell sweep was built with 8-lane vector registers and scatters (AVX-512): without
// them its lanes are emulated, and the row order is the better estimate (sweep_plan.hpp).
[[nodiscard]] bool cell_sweep_is_wide() noexcept;

}  // namespace fuzzyq::kernels

// SPDX-License-Identifier: MIT
// Block Gauss-Seidel as its definition says: the blocks one after another, each copied from the
// previous iterate and then swept in place, reading the other blocks from the previous iterate.
#include "../src/target.hpp"  // first: what the kernels include, then this copy's CPU target

#include "../src/entry_points.hpp"
#include "row_value_reference.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET {

namespace {
template <class Table>
double block_gauss_seidel(const Table& table, std::size_t actions, double gamma,
                          std::span<const double> previous, std::span<double> next,
                          std::size_t blocks, RowRule rule, BlockOrder order) {
  const std::size_t states = table.rows() / actions;
  double change = 0.0;
  std::vector<double> view(previous.begin(), previous.end());
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t first = b * states / blocks, end = (b + 1) * states / blocks;
    const std::size_t lo = first * actions, hi = end * actions;
    // What block b reads: the previous iterate, with its own rows replaced as they are updated.
    std::copy(previous.begin(), previous.end(), view.begin());
    for (std::size_t k = first; k < end; ++k) {
      const std::size_t i = order.empty() ? k : static_cast<std::size_t>(order[k]);
      for (std::size_t r = i * actions; r < (i + 1) * actions; ++r) {
        const double value = reference::row_value(table, actions, gamma, view.data(), r, rule);
        change = std::fmax(change, std::fabs(value - previous[r]));
        view[r] = value;
      }
    }
    std::copy(view.begin() + static_cast<std::ptrdiff_t>(lo),
              view.begin() + static_cast<std::ptrdiff_t>(hi),
              next.begin() + static_cast<std::ptrdiff_t>(lo));
  }
  return change;
}
}  // namespace

double block_gauss_seidel_sweep_reference(const CsrView& t, std::size_t actions, double gamma,
                                          std::span<const double> theta, std::span<double> next,
                                          std::size_t blocks, RowRule rule, BlockOrder order) {
  return block_gauss_seidel(t, actions, gamma, theta, next, blocks, rule, order);
}
double block_gauss_seidel_sweep_reference(const CsrViewFloat& t, std::size_t actions, double gamma,
                                          std::span<const double> theta, std::span<double> next,
                                          std::size_t blocks, RowRule rule, BlockOrder order) {
  return block_gauss_seidel(t, actions, gamma, theta, next, blocks, rule, order);
}
double block_gauss_seidel_sweep_reference(const StencilView& t, std::size_t actions, double gamma,
                                          std::span<const double> theta, std::span<double> next,
                                          std::size_t blocks, RowRule rule, BlockOrder order) {
  return block_gauss_seidel(t, actions, gamma, theta, next, blocks, rule, order);
}

double block_gauss_seidel_sweep_reference(const ExpectedStencilView& t, std::size_t actions,
                                          double gamma, std::span<const double> theta,
                                          std::span<double> next, std::size_t blocks,
                                          BlockOrder order) {
  return block_gauss_seidel(t, actions, gamma, theta, next, blocks, RowRule::paper, order);
}

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET

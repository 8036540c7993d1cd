// SPDX-License-Identifier: MIT
#include "target.hpp"  // first: what the kernels include, then this copy's CPU target

#include "entry_points.hpp"
#include "stencil_split9.hpp"
#include "sweep_drivers.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET {

namespace {
// The number of states, after checking that `blocks` can split them.
std::size_t checked_states(std::size_t rows, std::size_t actions, std::size_t blocks) {
  const std::size_t states = rows / actions;
  if (blocks == 0 || blocks > states) {
    throw std::invalid_argument("block_gauss_seidel_sweep: " + std::to_string(blocks) +
                                " blocks for " + std::to_string(states) + " states");
  }
  return states;
}

template <class Table>
double block_any(const Table& t, std::size_t actions, double gamma, std::span<const double> theta,
                 std::span<double> next, std::size_t blocks, RowRule rule, BlockOrder order) {
  const std::size_t states = checked_states(t.rows(), actions, blocks);
  const auto sweep = [&](const auto& row) {
    return detail::block_gauss_seidel_rows(states, actions, blocks, theta, next, row, order);
  };
  if constexpr (std::is_same_v<Table, StencilView>) {
    return detail::with_stencil_row(t, actions, gamma, rule, sweep);
  } else {
    return detail::with_csr_row(t, actions, gamma, rule, sweep);
  }
}
}  // namespace

double block_gauss_seidel_sweep(const CsrView& t, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> next,
                                std::size_t blocks, RowRule rule, BlockOrder order) {
  return block_any(t, actions, gamma, theta, next, blocks, rule, order);
}

double block_gauss_seidel_sweep(const CsrViewFloat& t, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> next,
                                std::size_t blocks, RowRule rule, BlockOrder order) {
  return block_any(t, actions, gamma, theta, next, blocks, rule, order);
}

double block_gauss_seidel_sweep(const StencilView& t, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> next,
                                std::size_t blocks, ThetaLayout layout, RowRule rule,
                                BlockOrder order) {
  if (layout == ThetaLayout::row_major)
    return block_any(t, actions, gamma, theta, next, blocks, rule, order);
  checked_states(t.rows(), actions, blocks);
  return detail::with_split9(
      t, actions, gamma, rule, "block_gauss_seidel_sweep", [&](const auto& body) {
        return detail::block_gauss_seidel_states9(body.states(), blocks, theta, next, body, order);
      });
}

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET

// SPDX-License-Identifier: MIT
// Algorithm 2's loop as written: each entry is overwritten as soon as it is computed, in the
// given order of states and actions.
#include "../src/target.hpp"  // first: what the kernels include, then this copy's CPU target

#include "../src/entry_points.hpp"
#include "row_value_reference.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET {

namespace {
template <class Table>
double gauss_seidel(const Table& table, std::size_t actions, double gamma, std::span<double> theta,
                    const VisitOrder& order, RowRule rule) {
  const std::size_t states = order.states.empty() ? table.rows() / actions : order.states.size();
  double change = 0.0;
  for (std::size_t s = 0; s < states; ++s) {
    const std::size_t i = order.states.empty() ? s : static_cast<std::size_t>(order.states[s]);
    for (std::size_t a = 0; a < actions; ++a) {
      const std::size_t j = order.actions.empty() ? a : static_cast<std::size_t>(order.actions[a]);
      const std::size_t r = i * actions + j;
      const double value = reference::row_value(table, actions, gamma, theta.data(), r, rule);
      change = std::fmax(change, std::fabs(value - theta[r]));
      theta[r] = value;
    }
  }
  return change;
}
}  // namespace

double gauss_seidel_sweep_reference(const CsrView& t, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order,
                                    RowRule rule) {
  return gauss_seidel(t, actions, gamma, theta, order, rule);
}
double gauss_seidel_sweep_reference(const CsrViewFloat& t, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order,
                                    RowRule rule) {
  return gauss_seidel(t, actions, gamma, theta, order, rule);
}
double gauss_seidel_sweep_reference(const StencilView& t, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order,
                                    RowRule rule) {
  return gauss_seidel(t, actions, gamma, theta, order, rule);
}

double gauss_seidel_sweep_reference(const ExpectedStencilView& t, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order) {
  return gauss_seidel(t, actions, gamma, theta, order, RowRule::paper);
}

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET

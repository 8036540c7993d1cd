// SPDX-License-Identifier: MIT
// The obvious loop of Algorithm 1: no blocking, no threads, no shared row body. This is the oracle
// the fast kernels are compared with, so it stays as plain as the paper's formula.
#include "../src/target.hpp"  // first: what the kernels include, then this copy's CPU target

#include "../src/entry_points.hpp"
#include "row_value_reference.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET {

namespace {
template <class Table>
double jacobi(const Table& table, std::size_t actions, double gamma, std::span<const double> theta,
              std::span<double> theta_next, RowRule rule) {
  double change = 0.0;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    theta_next[r] = reference::row_value(table, actions, gamma, theta.data(), r, rule);
    change = std::fmax(change, std::fabs(theta_next[r] - theta[r]));
  }
  return change;
}
}  // namespace

double jacobi_sweep_reference(const CsrView& t, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> next, RowRule rule) {
  return jacobi(t, actions, gamma, theta, next, rule);
}
double jacobi_sweep_reference(const CsrViewFloat& t, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> next, RowRule rule) {
  return jacobi(t, actions, gamma, theta, next, rule);
}
double jacobi_sweep_reference(const StencilView& t, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> next, RowRule rule) {
  return jacobi(t, actions, gamma, theta, next, rule);
}

double jacobi_sweep_reference(const ExpectedStencilView& t, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> next) {
  return jacobi(t, actions, gamma, theta, next, RowRule::paper);
}

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET

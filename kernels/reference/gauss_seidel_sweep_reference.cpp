// SPDX-License-Identifier: MIT
// Algorithm 2's loop as written: each entry is overwritten as soon as it is computed.
#include <cmath>

#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "row_value_reference.hpp"

namespace fuzzyq::kernels {

namespace {
template <class Table>
double gauss_seidel(const Table& table, std::size_t actions, double gamma,
                    std::span<double> theta) {
  double change = 0.0;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const double value = reference::row_value(table, actions, gamma, theta.data(), r);
    change = std::fmax(change, std::fabs(value - theta[r]));
    theta[r] = value;
  }
  return change;
}
}  // namespace

double gauss_seidel_sweep_reference(const CsrView& t, std::size_t actions, double gamma,
                                    std::span<double> theta) {
  return gauss_seidel(t, actions, gamma, theta);
}
double gauss_seidel_sweep_reference(const CsrViewFloat& t, std::size_t actions, double gamma,
                                    std::span<double> theta) {
  return gauss_seidel(t, actions, gamma, theta);
}
double gauss_seidel_sweep_reference(const StencilView& t, std::size_t actions, double gamma,
                                    std::span<double> theta) {
  return gauss_seidel(t, actions, gamma, theta);
}

}  // namespace fuzzyq::kernels

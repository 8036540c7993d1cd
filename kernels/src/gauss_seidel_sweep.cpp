// SPDX-License-Identifier: MIT
#include "target.hpp"  // first: what the kernels include, then this copy's CPU target

#include "entry_points.hpp"
#include "stencil_split9.hpp"
#include "sweep_drivers.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET {

namespace {
template <class Table>
double gauss_seidel_any(const Table& t, std::size_t actions, double gamma, std::span<double> theta,
                        const VisitOrder& order, RowRule rule) {
  const auto sweep = [&](const auto& row) {
    return detail::gauss_seidel_rows(t.rows(), actions, theta, row, order);
  };
  if constexpr (std::is_same_v<Table, StencilView>) {
    return detail::with_stencil_row(t, actions, gamma, rule, sweep);
  } else {
    return detail::with_csr_row(t, actions, gamma, rule, sweep);
  }
}
}  // namespace

double gauss_seidel_sweep(const CsrView& t, std::size_t actions, double gamma,
                          std::span<double> theta, const VisitOrder& order, RowRule rule) {
  return gauss_seidel_any(t, actions, gamma, theta, order, rule);
}

double gauss_seidel_sweep(const CsrViewFloat& t, std::size_t actions, double gamma,
                          std::span<double> theta, const VisitOrder& order, RowRule rule) {
  return gauss_seidel_any(t, actions, gamma, theta, order, rule);
}

double gauss_seidel_sweep(const StencilView& t, std::size_t actions, double gamma,
                          std::span<double> theta, ThetaLayout layout, const VisitOrder& order,
                          RowRule rule) {
  if (layout == ThetaLayout::row_major)
    return gauss_seidel_any(t, actions, gamma, theta, order, rule);
  return detail::with_split9(t, actions, gamma, rule, "gauss_seidel_sweep", [&](const auto& body) {
    return detail::gauss_seidel_states9(body.states(), theta, body, order);
  });
}

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET

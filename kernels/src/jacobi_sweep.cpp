// SPDX-License-Identifier: MIT
#include "target.hpp"  // first: what the kernels include, then this copy's CPU target

#include "entry_points.hpp"
#include "stencil_split9.hpp"
#include "sweep_drivers.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET {

namespace {
template <class Table>
double jacobi_any(const Table& t, std::size_t actions, double gamma, std::span<const double> theta,
                  std::span<double> next, RowRule rule, RowRange rows) {
  const auto sweep = [&](const auto& row) {
    return detail::jacobi_rows(rows.begin, rows.end, actions, theta, next, row);
  };
  if constexpr (std::is_same_v<Table, StencilView>) {
    return detail::with_stencil_row(t, actions, gamma, rule, sweep);
  } else {
    return detail::with_csr_row(t, actions, gamma, rule, sweep);
  }
}
}  // namespace

double jacobi_sweep(const CsrView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, RowRange rows,
                    RowRule rule) {
  return jacobi_any(t, actions, gamma, theta, next, rule, rows);
}

double jacobi_sweep(const CsrViewFloat& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, RowRange rows,
                    RowRule rule) {
  return jacobi_any(t, actions, gamma, theta, next, rule, rows);
}

double jacobi_sweep(const StencilView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, RowRange rows,
                    RowRule rule) {
  return jacobi_any(t, actions, gamma, theta, next, rule, rows);
}

double jacobi_sweep(const StencilView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, ThetaLayout layout,
                    RowRule rule) {
  if (layout == ThetaLayout::row_major)
    return jacobi_any(t, actions, gamma, theta, next, rule, {0, t.rows()});
  return detail::with_split9(t, actions, gamma, rule, "jacobi_sweep", [&](const auto& body) {
    return detail::jacobi_state_blocks(body.states(), [&](std::size_t begin, std::size_t end) {
      return body.states(theta.data(), begin, end, next.data());
    });
  });
}

bool split9_sweeps_built() noexcept { return !FUZZYQ_KERNEL_LEAN; }

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET

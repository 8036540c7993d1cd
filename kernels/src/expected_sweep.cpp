// SPDX-License-Identifier: MIT
// The sweeps of a stochastic table: the drivers of the deterministic sweeps (sweep_drivers.hpp)
// over a row body that is the expectation of the deterministic row bodies (row_backup.hpp) over
// the row's K sub-rows.
#include "target.hpp"  // first: what the kernels include, then this copy's CPU target

#include "entry_points.hpp"
#include "sweep_drivers.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET {

namespace {
// f(row) with row(src, r, scratch) = sum_s p_s sub_row(src, r K + s, scratch), the samples added in
// order through one chain of multiply-adds from 0 (as reference::row_value).
template <class F>
double with_expected_row(const ExpectedStencilView& t, std::size_t actions, double gamma, F&& f) {
  const std::size_t k = t.samples();
  const double* p = t.probability.data();
  return detail::with_stencil_row(t.sub, actions, gamma, RowRule::paper, [&](const auto& sub_row) {
    return f([&, k, p](const auto& src, std::size_t r, double* scratch) {
      double value = 0.0;
      for (std::size_t s = 0; s < k; ++s)
        value = detail::madd(p[s], sub_row(src, r * k + s, scratch), value);
      return value;
    });
  });
}
}  // namespace

double jacobi_sweep(const ExpectedStencilView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, RowRange rows) {
  return with_expected_row(t, actions, gamma, [&](const auto& row) {
    return detail::jacobi_rows(rows.begin, rows.end, actions, theta, next, row);
  });
}

double gauss_seidel_sweep(const ExpectedStencilView& t, std::size_t actions, double gamma,
                          std::span<double> theta, const VisitOrder& order) {
  return with_expected_row(t, actions, gamma, [&](const auto& row) {
    return detail::gauss_seidel_rows(t.rows(), actions, theta, row, order);
  });
}

double block_gauss_seidel_sweep(const ExpectedStencilView& t, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> next,
                                std::size_t blocks, BlockOrder order) {
  const std::size_t states = t.rows() / actions;
  return with_expected_row(t, actions, gamma, [&](const auto& row) {
    return detail::block_gauss_seidel_rows(states, actions, blocks, theta, next, row, order);
  });
}

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET

// SPDX-License-Identifier: MIT
// The sweeps of a stochastic table: the Gauss-Seidel drivers (sweep_drivers.hpp) over a row body
// that is the expectation of the deterministic row bodies (row_backup.hpp) over the row's K
// sub-rows, and the step that adds one node's deterministic Jacobi values into the expectation
// (the Jacobi sweep itself is composed in dispatch.cpp from the deterministic sweeps).
#include "target.hpp"  // first: what the kernels include, then this copy's CPU target

#include "entry_points.hpp"
#include "sweep_drivers.hpp"

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET {

namespace {
// f(row) with row(src, r, scratch) = sum_s p_s sub_row(src, s R + r, scratch) (node-major
// sub-rows, R rows), the samples added in order through one chain of multiply-adds from 0 (as
// reference::row_value).
template <class F>
double with_expected_row(const ExpectedStencilView& t, std::size_t actions, double gamma, F&& f) {
  const std::size_t k = t.samples(), rows = t.rows();
  const double* p = t.probability.data();
  return detail::with_stencil_row(t.sub, actions, gamma, RowRule::paper, [&](const auto& sub_row) {
    return f([&, k, rows, p](const auto& src, std::size_t r, double* scratch) {
      double value = 0.0;
      for (std::size_t s = 0; s < k; ++s)
        value = detail::madd(p[s], sub_row(src, s * rows + r, scratch), value);
      return value;
    });
  });
}
}  // namespace

double expected_accumulate(double p, std::span<const double> values, std::span<double> acc,
                           std::span<const double> theta, std::size_t begin, std::size_t end,
                           bool first, bool last) {
  constexpr std::size_t kGrain = 16384;
  return detail::parallel_block_max(begin, end, kGrain, [&](std::size_t b, std::size_t e) {
    double change = 0.0;
    for (std::size_t k = b; k != e; ++k) {
      const double value = detail::madd(p, values[k], first ? 0.0 : acc[k]);
      acc[k] = value;
      if (last) change = std::max(change, detail::abs_diff(value, theta[k]));
    }
    return change;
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

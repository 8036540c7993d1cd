// SPDX-License-Identifier: MIT
// The sweeps of a stochastic table: the drivers of the deterministic sweeps (sweep_drivers.hpp)
// over a row body that is the expectation of the deterministic row bodies (row_backup.hpp) over
// the row's K sub-rows.
#include "target.hpp"  // first: what the kernels include, then this copy's CPU target

#include "entry_points.hpp"
#include "stencil_row_group.hpp"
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

// Jacobi over the expected rows with the sub-rows in groups (stencil_row_group.hpp), for 2 to
// kMaxGroupActions actions: a block's sub-rows are consecutive, so the grouped body takes them
// kRows at a time into the block's scratch (the one-row body the groups it does not take), and
// each row's expectation is then formed from its K values in order, as with_expected_row forms it.
template <class Body, class SubRow>
double jacobi_expected_groups(const ExpectedStencilView& t, std::size_t begin, std::size_t end,
                              std::size_t actions, std::span<const double> theta,
                              std::span<double> next, const Body& body, const SubRow& sub_row) {
  const std::size_t k = t.samples();
  const double* p = t.probability.data();
  constexpr std::size_t kRows = Body::kRows;
  // About as many sub-rows a block as jacobi_rows has rows.
  const std::size_t grain = std::max<std::size_t>(1, 4096 / k);
  return detail::parallel_block_max(begin, end, grain, [&](std::size_t b, std::size_t e) {
    detail::ActionScratch acc(actions);
    detail::CancelCheck check(actions * kRows);
    const detail::OneTheta src{theta.data()};
    const std::size_t first = b * k, last = e * k;
    std::vector<double> values(last - first);
    std::size_t q = first;
    for (; last - q >= kRows; q += kRows) {
      if (check.cancelled()) return 0.0;
      if (body.plain(q)) {
        body.group(src, q, values.data() + (q - first));
      } else {
        for (std::size_t g = 0; g < kRows; ++g)
          values[q - first + g] = sub_row(src, q + g, acc.data());
      }
    }
    for (; q != last; ++q) values[q - first] = sub_row(src, q, acc.data());
    double change = 0.0;
    for (std::size_t r = b; r != e; ++r) {
      double value = 0.0;
      for (std::size_t s = 0; s < k; ++s)
        value = detail::madd(p[s], values[(r - b) * k + s], value);
      change = std::max(change, detail::abs_diff(value, theta[r]));
      next[r] = value;
    }
    return change;
  });
}
}  // namespace

double jacobi_sweep(const ExpectedStencilView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, RowRange rows) {
  if constexpr (!FUZZYQ_KERNEL_LEAN) {
    if (actions >= 2 && actions <= detail::kMaxGroupActions) {
      return detail::with_row_group(
          t.sub, actions, gamma, RowRule::paper, [&](const auto& body, const auto& sub_row) {
            return jacobi_expected_groups(t, rows.begin, rows.end, actions, theta, next, body,
                                          sub_row);
          });
    }
  }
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

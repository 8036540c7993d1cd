// SPDX-License-Identifier: MIT
#include "target.hpp"  // first: what the kernels include, then this copy's CPU target

#include "entry_points.hpp"
#include "stencil_row_group.hpp"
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
    if constexpr (!FUZZYQ_KERNEL_LEAN) {
      if (actions >= 2 && actions <= detail::kMaxGroupActions) {
        return detail::with_row_group(t, actions, gamma, rule,
                                      [&](const auto& body, const auto& row) {
                                        return detail::jacobi_row_groups(
                                            rows.begin, rows.end, actions, theta, next, body, row);
                                      });
      }
    }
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
    return detail::jacobi_state_blocks(0, body.states(), [&](std::size_t begin, std::size_t end) {
      return body.states(theta.data(), begin, end, next.data());
    });
  });
}

double jacobi_sweep_split9_window(const StencilView& t, double gamma, std::span<const double> theta,
                                  std::span<double> next, std::size_t window_states,
                                  std::size_t offset, RowRange rows, RowRule rule) {
  const std::size_t states = t.rows() / 9;
  if (theta.size() != 9 * window_states || next.size() != theta.size() || offset > window_states ||
      states > window_states - offset) {
    throw std::invalid_argument("jacobi_sweep_split9_window: theta has " +
                                std::to_string(theta.size()) + " and theta_next " +
                                std::to_string(next.size()) + " entries for a window of " +
                                std::to_string(window_states) + " states holding the table's " +
                                std::to_string(states) + " from state " + std::to_string(offset));
  }
  if (rows.begin % 9 != 0 || rows.end % 9 != 0 || rows.begin > rows.end || rows.end > t.rows()) {
    throw std::invalid_argument("jacobi_sweep_split9_window: rows [" + std::to_string(rows.begin) +
                                ", " + std::to_string(rows.end) +
                                ") are not whole states of the table's " +
                                std::to_string(t.rows()) + " rows");
  }
  if (rows.begin == rows.end) return 0.0;
  const double* lines = theta.data() + 8 * offset;
  const double* last = theta.data() + 8 * window_states + offset;
  double* next_lines = next.data() + 8 * offset;
  double* next_last = next.data() + 8 * window_states + offset;
  return detail::with_split9(
      t, 9, gamma, rule, "jacobi_sweep_split9_window", [&](const auto& body) {
        return detail::jacobi_state_blocks(
            rows.begin / 9, rows.end / 9, [&](std::size_t begin, std::size_t end) {
              return body.states(lines, last, begin, end, next_lines, next_last);
            });
      });
}

bool split9_sweeps_built() noexcept { return !FUZZYQ_KERNEL_LEAN; }

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET

// SPDX-License-Identifier: MIT
#include "fuzzyq/solver.hpp"

#include <fmt/format.h>
#include <chrono>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "aligned_buffer.hpp"
#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"
#include "thread_arena.hpp"

namespace fuzzyq {

std::string_view to_string(Variant v) noexcept {
  return v == Variant::parallel ? "parallel" : "serial";
}

std::string_view to_string(StopReason r) noexcept {
  switch (r) {
    case StopReason::converged:
      return "converged";
    case StopReason::max_iterations:
      return "max_iterations";
    case StopReason::stopped_by_observer:
      return "stopped_by_observer";
  }
  return "unknown";
}

Variant parse_variant(std::string_view text) {
  if (text == "parallel") return Variant::parallel;
  if (text == "serial") return Variant::serial;
  throw std::invalid_argument(fmt::format("unknown variant '{}' (known: parallel, serial)", text));
}

namespace {

// Index order of a grid with the first dimension fastest, as C indices (last dimension fastest).
std::vector<std::int32_t> first_fastest(const std::vector<std::size_t>& counts) {
  std::size_t total = 1;
  for (std::size_t n : counts) total *= n;
  std::vector<std::size_t> strides(counts.size(), 1);
  for (std::size_t k = counts.size(); k-- > 1;) strides[k - 1] = strides[k] * counts[k];
  std::vector<std::int32_t> order(total);
  for (std::size_t m = 0; m < total; ++m) {
    std::size_t rest = m, c = 0;
    for (std::size_t k = 0; k < counts.size(); ++k) {
      c += (rest % counts[k]) * strides[k];
      rest /= counts[k];
    }
    order[m] = static_cast<std::int32_t>(c);
  }
  return order;
}

template <class Table>
SolveResult solve_table(const Table& table, Variant variant, const SolverOptions& options,
                        const IterationObserver& observer, const GridShape* shape) {
  validate(options);
  SerialVisit visit;
  if (variant == Variant::serial && options.serial_order != SerialOrder::c) {
    if (shape == nullptr) {
      throw std::invalid_argument(
          "the serial variant's MATLAB order needs the grid's shape: solve a CompiledModel");
    }
    visit = serial_visit(options.serial_order, *shape);
  }
  const kernels::VisitOrder order{visit.states, visit.actions};
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto view = table.view();
  const std::size_t m = table.actions();

  SolveResult result;
  result.variant = variant;
  result.options = options;
  result.states = table.states();
  result.actions = m;
  result.threads = variant == Variant::parallel ? detail::resolve_threads(options.threads) : 1;

  // The sweeps work on 64-byte aligned buffers in the kernel's preferred theta layout (split9 for
  // the stencil with 9 actions: docs/PERFORMANCE.md); the result is converted to row-major at the
  // end. theta_0 = 0 (Algorithms 1 and 2, line 1) is the same in every layout.
  kernels::ThetaLayout layout = kernels::ThetaLayout::row_major;
  if constexpr (std::is_same_v<Table, StencilTable>)
    layout = kernels::preferred_theta_layout(view, m);
  detail::AlignedBuffer theta(table.rows());
  detail::AlignedBuffer spare(variant == Variant::parallel ? table.rows() : 0);

  // One sweep of the chosen algorithm; the parallel one double-buffers theta.
  const auto sweep = [&]() -> double {
    double change = 0.0;
    if constexpr (std::is_same_v<Table, StencilTable>) {
      if (variant == Variant::serial)
        return kernels::gauss_seidel_sweep(view, m, options.gamma, theta.span(), layout, order);
      change = kernels::jacobi_sweep(view, m, options.gamma, theta.span(), spare.span(), layout);
    } else {
      if (variant == Variant::serial)
        return kernels::gauss_seidel_sweep(view, m, options.gamma, theta.span(), order);
      change = kernels::jacobi_sweep(view, m, options.gamma, theta.span(), spare.span());
    }
    theta.swap(spare);
    return change;
  };

  detail::run_with_threads(result.threads, [&] {
    while (result.iterations < options.max_iter) {
      const double change = sweep();
      ++result.iterations;
      result.deltas.push_back(change);
      const bool converged = change <= options.delta;
      if (observer) {
        const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
        const ObserverAction action = observer({variant, result.iterations, change, options.delta,
                                                options.gamma, seconds, options.max_iter});
        if (action == ObserverAction::stop && !converged) {
          result.stop_reason = StopReason::stopped_by_observer;
          return;
        }
      }
      if (converged) {
        result.stop_reason = StopReason::converged;
        return;
      }
    }
    result.stop_reason = StopReason::max_iterations;
  });
  result.theta.resize(table.rows());
  kernels::from_theta_layout(layout, m, theta.span(), result.theta);
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace

SolveResult solve(const CompiledModel& model, Variant variant, const SolverOptions& options,
                  const IterationObserver& observer) {
  return std::visit(
      [&](const auto& table) {
        return solve_table(table, variant, options, observer, &model.shape());
      },
      model.table());
}

SolveResult solve(const TransitionTable& table, Variant variant, const SolverOptions& options,
                  const IterationObserver& observer) {
  return solve_table(table, variant, options, observer, nullptr);
}

SerialVisit serial_visit(SerialOrder order, const GridShape& shape) {
  if (order == SerialOrder::c) return {};
  return {first_fastest(shape.states), first_fastest(shape.actions)};
}

}  // namespace fuzzyq

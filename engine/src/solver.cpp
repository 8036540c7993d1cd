// SPDX-License-Identifier: MIT
#include "fuzzyq/solver.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <utility>

#include "aligned_buffer.hpp"
#include "body_trials.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/kernels/cell_table.hpp"
#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/huge_pages.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"
#include "fuzzyq/log.hpp"
#include "fuzzyq/plan_wisdom.hpp"
#include "fuzzyq/sweep_loop.hpp"
#include "fuzzyq/value_order.hpp"
#include "fuzzyq/verification.hpp"
#include "sweep_buffers.hpp"
#include "sweep_canceller.hpp"
#include "sweep_planner.hpp"
#include "sweep_setup.hpp"
#include "thread_arena.hpp"

namespace fuzzyq {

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

namespace detail {
namespace {

// The smallest and largest now[i] - before[i], in parallel (an exact reduction: any thread count
// gives the same pair).
std::pair<double, double> change_range(std::span<const double> now,
                                       std::span<const double> before) {
  using Range = std::pair<double, double>;
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, now.size(), 1 << 14),
      Range{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()},
      [&](const tbb::blocked_range<std::size_t>& r, Range acc) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const double d = now[i] - before[i];
          acc.first = std::min(acc.first, d);
          acc.second = std::max(acc.second, d);
        }
        return acc;
      },
      [](const Range& a, const Range& b) {
        return Range{std::min(a.first, b.first), std::max(a.second, b.second)};
      });
}

}  // namespace
}  // namespace detail

namespace detail {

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

}  // namespace detail

namespace {

// The executor of one variant's solve over one table: the decisions are made before the first
// sweep (detail::setup_sweeps: checks, rule, visit order, threads, blocks, the first body), the
// buffers hold the iterate in the running body's layout (detail::SweepBuffers), and the one
// iteration loop (fuzzyq/sweep_loop.hpp) runs the sweeps, with the sweep plan's trials
// (detail::BodyTrials) as its hooks.
template <class Table>
SolveResult solve_table(const Table& table, Variant variant, const SolverOptions& options,
                        const IterationObserver& observer, const GridShape* shape,
                        const StartView& start, const StopRequest& stop = {}) {
  validate(options);
  check_sweep_terms(table.rows(), detail::table_corners(table), table.actions(), options);
  check_start(start, table.rows());
  using Clock = std::chrono::steady_clock;
  const auto began = Clock::now();  // the value order's sort is part of the solve
  detail::SweepSetup s = detail::setup_sweeps(table, variant, options, shape, start);
  constexpr bool kStencil = std::is_same_v<Table, StencilTable>;
  const auto view = table.view();
  const std::size_t m = table.actions();
  const double gamma = options.gamma;

  SolveResult result;
  result.variant = variant;
  result.options = options;
  if (s.by_value) result.value_order = s.visit.states;
  result.states = table.states();
  result.actions = m;
  result.threads = s.threads;
  result.blocks = static_cast<int>(s.blocks);

  detail::SweepBuffers<Table> buffers(table, s.choice, !s.serial, start.theta, s.body, variant);
  const kernels::VisitOrder order{s.visit.states, s.visit.actions};
  std::optional<detail::SlicedSweeps> sliced;
  if (s.serial) sliced.emplace(stop, table.states(), m, order);
  detail::SweepCanceller canceller(stop);
  // The Jacobi and block sweeps double-buffer theta, so a stop may abandon them half-way; the
  // serial one updates theta in place, in slices a stop may end (detail::SlicedSweeps).
  const auto double_buffered = [&](const auto& sweep_into_spare) -> std::optional<double> {
    double change = 0.0;
    if (!canceller.run([&] { change = sweep_into_spare(); })) return std::nullopt;
    buffers.swap();
    return change;
  };
  const auto sweep = [&]() -> std::optional<double> {
    const auto theta = buffers.theta();
    if (s.block) {
      return double_buffered([&] {
        if constexpr (kStencil) {
          return kernels::block_gauss_seidel_sweep(view, m, gamma, theta, buffers.spare(), s.blocks,
                                                   buffers.layout(), s.rule, s.block_order);
        } else {
          return kernels::block_gauss_seidel_sweep(view, m, gamma, theta, buffers.spare(), s.blocks,
                                                   s.rule, s.block_order);
        }
      });
    }
    if (s.serial) {
      return sliced->run(
          theta, [&](const kernels::VisitOrder& part, bool cancellable) -> std::optional<double> {
            double change = 0.0;
            const auto sweep_part = [&] {
              if constexpr (kStencil) {
                change = kernels::gauss_seidel_sweep(view, m, gamma, theta, buffers.layout(), part,
                                                     s.rule);
              } else {
                change = kernels::gauss_seidel_sweep(view, m, gamma, theta, part, s.rule);
              }
            };
            if (!cancellable) {
              sweep_part();
              return change;
            }
            if (!canceller.run(sweep_part)) return std::nullopt;
            return change;
          });
    }
    return double_buffered([&] {
      if constexpr (detail::SweepBuffers<Table>::kBodies) {
        if (s.body == detail::kCells)
          return kernels::jacobi_sweep(buffers.cells(), gamma, theta, buffers.spare(), s.rule);
        return kernels::jacobi_sweep(view, m, gamma, theta, buffers.spare(), buffers.layout(),
                                     s.rule);
      } else {
        return kernels::jacobi_sweep(view, m, gamma, theta, buffers.spare(), s.rule);
      }
    });
  };

  detail::BodyTrials trials(s, options, variant);
  const auto use_body = [&](detail::Body b) {
    buffers.use_body(b);
    s.body = b;
  };
  SweepLoop loop;
  if (options.certificate == Certificate::span) {
    loop.terminal_rows = std::any_of(table.terminal().begin(), table.terminal().end(),
                                     [](std::uint8_t t) { return t != 0; });
    // After a sweep, spare holds the iterate before it, in theta's layout.
    loop.change_range = [&] { return detail::change_range(buffers.theta(), buffers.spare()); };
  }
  loop.sweep = sweep;
  loop.stop_requested = stop;
  loop.theta = [&] { return buffers.row_major(); };
  loop.before_sweep = [&](int swept) {
    if (swept == 0) use_body(s.body);
    if (const auto next = trials.before_sweep()) use_body(*next);
  };
  loop.after_sweep = [&](int swept, double change, double took, bool converged) {
    if (const auto kept = trials.after_sweep(swept, change, took, converged, result.iterations)) {
      use_body(*kept);
      if (*kept != detail::kCells) buffers.drop_cells();  // its memory back
    }
  };
  detail::run_with_threads(result.threads,
                           [&] { run_sweep_loop(result, start, observer, loop, began); });
  trials.finish();

  result.plan = std::move(s.plan);
  if (s.choice) result.plan.body = detail::body_name(s.body);
  result.plan.layout = buffers.layout() == kernels::ThetaLayout::split9 ? "split9" : "row-major";
  result.options.sweep_order = s.body;
  kernels::resize_on_huge_pages(result.theta, table.rows());
  buffers.write_row_major(result.theta);
  // The span certificate's midpoint, unless theta is a finished span solve's start as it was.
  if (result.iterations > start.iterations && result.span.shift != 0.0) {
    for (double& x : result.theta) x += result.span.shift;
  }
  check_finite_theta(result, result.theta);
  result.seconds = std::chrono::duration<double>(Clock::now() - began).count();
  return result;
}

}  // namespace

std::size_t block_count(Variant variant, const SolverOptions& options, std::size_t states) {
  if (!is_block(variant)) return 0;
  return std::min<std::size_t>(static_cast<std::size_t>(detail::resolve_threads(options.threads)),
                               states);
}

SolveStart continue_from(const SolveResult& r) {
  SolveStart start{r.theta, r.iterations, r.deltas};
  if (r.options.certificate == Certificate::span && r.converged()) start.span = r.span;
  start.value_order = r.value_order;
  return start;
}

namespace {

// A resume whose record says it is finished returns without a sweep (bitwise the solve it
// continues), so that record is checked first: the bound it claims against one sweep from its
// theta (verification.hpp). A last delta edited down in a checkpoint is refused, not believed.
void check_finished_start(const CompiledModel& model, Variant variant, const SolverOptions& options,
                          const SolveStart& start) {
  if (start.iterations == 0 || start.theta.empty()) return;
  SolveResult claim;
  claim.variant = variant;
  claim.options = options;
  claim.deltas = start.deltas;
  claim.stop_reason = StopReason::converged;
  if (start.span) claim.span = *start.span;
  const bool finished =
      options.certificate == Certificate::span
          ? start.span.has_value() && claim.error_bound() <= options.bound
          : !start.deltas.empty() && meets_stop_rule(options, start.deltas.back());
  if (!finished) return;
  claim.terminal_rows = std::visit(
      [](const auto& table) {
        return std::any_of(table.terminal().begin(), table.terminal().end(),
                           [](std::uint8_t f) { return f != 0; });
      },
      model.table());
  (void)verify_theta(model, start.theta, options.gamma, claim.error_bound(),
                     fmt::format("the {} start that claims to be finished after {} sweeps",
                                 to_string(variant), start.iterations),
                     options.threads);
}

}  // namespace

SolveResult solve(const CompiledModel& model, Variant variant, const SolverOptions& options,
                  const IterationObserver& observer, const SolveStart& start,
                  const StopRequest& stop) {
  check_finished_start(model, variant, options, start);
  return std::visit(
      [&](const auto& table) {
        return solve_table(table, variant, options, observer, &model.shape(), start, stop);
      },
      model.table());
}

SolveResult solve(const CompiledModel& model, Variant variant, const SolverOptions& options,
                  const IterationObserver& observer, std::span<const double> theta0) {
  return std::visit(
      [&](const auto& table) {
        return solve_table(table, variant, options, observer, &model.shape(), theta0);
      },
      model.table());
}

SolveResult solve(const TransitionTable& table, Variant variant, const SolverOptions& options,
                  const IterationObserver& observer, std::span<const double> theta0) {
  return solve_table(table, variant, options, observer, nullptr, theta0);
}

std::vector<SolveResult> solve_all(const CompiledModel& model, const std::vector<Variant>& variants,
                                   const SolverOptions& options, const IterationObserver& observer,
                                   const std::vector<std::vector<double>>& theta0) {
  std::vector<SolveStart> starts;
  for (const auto& t : theta0) starts.push_back({t, 0, {}});
  return solve_all(model, variants, options, observer, starts);
}

std::vector<SolveResult> solve_all(const CompiledModel& model, const std::vector<Variant>& variants,
                                   const SolverOptions& options, const IterationObserver& observer,
                                   const std::vector<SolveStart>& starts, const StopRequest& stop) {
  validate(options);
  if (!starts.empty() && starts.size() != variants.size()) {
    throw std::invalid_argument(
        fmt::format("solve_all: {} theta_0 for {} variants", starts.size(), variants.size()));
  }
  const SolveStart none;
  const auto start_of = [&](std::size_t k) -> const SolveStart& {
    return starts.empty() ? none : starts[k];
  };
  const int total = detail::resolve_threads(options.threads);
  std::vector<std::size_t> together, alone;
  for (std::size_t k = 0; k < variants.size(); ++k)
    (is_block(variants[k]) ? alone : together).push_back(k);
  std::vector<std::optional<SolveResult>> results(variants.size());
  const auto serial_count = static_cast<int>(std::count_if(
      together.begin(), together.end(), [&](std::size_t k) { return is_serial(variants[k]); }));
  const int jacobi_count = static_cast<int>(together.size()) - serial_count;
  if (together.size() >= 2 && total >= static_cast<int>(together.size())) {
    // Serial variants take one thread each; the Jacobi ones share the others.
    const int spare = total - serial_count;
    std::vector<std::thread> workers;
    std::vector<std::exception_ptr> errors(variants.size());
    int jacobi_seen = 0;
    for (std::size_t k : together) {
      SolverOptions o = options;
      if (is_serial(variants[k])) {
        o.threads = 1;
      } else {
        o.threads = spare / jacobi_count + (jacobi_seen++ < spare % jacobi_count ? 1 : 0);
      }
      workers.emplace_back([&, k, o] {
        try {
          results[k] = solve(model, variants[k], o, observer, start_of(k), stop);
        } catch (...) {
          errors[k] = std::current_exception();
        }
      });
    }
    for (std::thread& w : workers) w.join();
    for (const std::exception_ptr& e : errors) {
      if (e) std::rethrow_exception(e);
    }
  } else {
    for (std::size_t k : together)
      results[k] = solve(model, variants[k], options, observer, start_of(k), stop);
  }
  for (std::size_t k : alone)
    results[k] = solve(model, variants[k], options, observer, start_of(k), stop);
  std::vector<SolveResult> out;
  for (auto& r : results) out.push_back(std::move(*r));
  return out;
}

SerialVisit serial_visit(SerialOrder order, const GridShape& shape) {
  if (order == SerialOrder::c) return {};
  if (order == SerialOrder::value) {
    throw std::invalid_argument(
        "serial_order = value is built from a solve's start theta, not from the grid alone "
        "(fuzzyq/value_order.hpp)");
  }
  return {detail::first_fastest(shape.states), detail::first_fastest(shape.actions)};
}

}  // namespace fuzzyq

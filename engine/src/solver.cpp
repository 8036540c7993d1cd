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
#include "sweep_canceller.hpp"
#include "sweep_planner.hpp"
#include "thread_arena.hpp"

namespace fuzzyq {

std::string_view to_string(Variant v) noexcept {
  switch (v) {
    case Variant::parallel:
      return "parallel";
    case Variant::serial:
      return "serial";
    case Variant::parallel_self:
      return "parallel-self";
    case Variant::serial_self:
      return "serial-self";
    case Variant::block_gs:
      return "block-gs";
    case Variant::block_gs_self:
      return "block-gs-self";
  }
  return "unknown";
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
  for (Variant v : {Variant::parallel, Variant::serial, Variant::parallel_self,
                    Variant::serial_self, Variant::block_gs, Variant::block_gs_self}) {
    if (text == to_string(v)) return v;
  }
  throw std::invalid_argument(fmt::format(
      "unknown variant '{}' (known: parallel, serial, parallel-self, serial-self, block-gs, "
      "block-gs-self)",
      text));
}

std::vector<Variant> parse_variants(std::string_view text) {
  if (text == "both") return {Variant::parallel, Variant::serial};
  if (text == "all") {
    return {Variant::parallel,    Variant::serial,   Variant::parallel_self,
            Variant::serial_self, Variant::block_gs, Variant::block_gs_self};
  }
  std::vector<Variant> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item =
        text.substr(start, comma == std::string_view::npos ? comma : comma - start);
    Variant v{};
    try {
      v = parse_variant(item);
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument(
          fmt::format("'{}': '{}' is not one of parallel, serial, parallel-self, serial-self, "
                      "block-gs, block-gs-self (or both, all)",
                      text, item));
    }
    if (std::find(out.begin(), out.end(), v) != out.end())
      throw std::invalid_argument(fmt::format("'{}' names {} twice", text, item));
    out.push_back(v);
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

std::string variants_text(const std::vector<Variant>& variants) {
  std::string out;
  for (Variant v : variants) {
    if (!out.empty()) out += ',';
    out += to_string(v);
  }
  return out;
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

// 2^d x M for a stencil table: the multiply-adds of one row.
template <class View>
std::size_t view_terms(const View& view, std::size_t actions) {
  if constexpr (std::is_same_v<View, kernels::StencilView>) {
    return (std::size_t{1} << view.dims) * actions;
  } else {
    return 0;
  }
}

// The most entries (corners) a row of the table has.
std::size_t table_corners(const StencilTable& t) { return std::size_t{1} << t.dims(); }

// What a measured plan is kept under (fuzzyq/plan_wisdom.hpp): the CPU, the kernels' copy, the
// stencil's shape, the rows to the power of two (where the table leaves the caches), the rule and
// the threads.
template <class View>
std::string wisdom_key(const SolveResult& result, const SweepPlan& plan, const View& view,
                       std::size_t actions, kernels::RowRule rule) {
  if constexpr (!std::is_same_v<View, kernels::StencilView>) {
    return {};  // a CSR table has one body: nothing to keep
  } else {
    std::size_t rows_log2 = 0;
    while ((std::size_t{2} << rows_log2) <= view.rows()) ++rows_log2;
    return fmt::format(
        "{} | {} | stencil, {} dimensions, {} actions, {} terms per row, 2^{} rows, {} rule, {} "
        "threads",
        cpu_model_name(), plan.cpu_target, view.dims, actions, view_terms(view, actions), rows_log2,
        rule == kernels::RowRule::self ? "self" : "paper", result.threads);
  }
}
template <class Table>
std::size_t table_corners(const Table& t) {
  std::size_t most = 0;
  const auto& ptr = t.row_ptr();
  for (std::size_t r = 0; r + 1 < ptr.size(); ++r)
    most = std::max<std::size_t>(most, static_cast<std::size_t>(ptr[r + 1] - ptr[r]));
  return most;
}

template <class Table>
SolveResult solve_table(const Table& table, Variant variant, const SolverOptions& options,
                        const IterationObserver& observer, const GridShape* shape,
                        const StartView& start, const StopRequest& stop = {}) {
  validate(options);
  check_sweep_terms(table.rows(), table_corners(table), table.actions(), options);
  check_start(start, table.rows());
  const bool serial = is_serial(variant);
  const bool block = is_block(variant);
  const kernels::RowRule rule = is_self(variant) ? kernels::RowRule::self : kernels::RowRule::paper;
  if (block && options.serial_order == SerialOrder::matlab) {
    throw std::invalid_argument(
        "block Gauss-Seidel sweeps its blocks in row order (c) or value order, not matlab");
  }
  const bool by_value = (serial || block) && options.serial_order == SerialOrder::value;
  if (by_value && start.iterations > 0 && start.value_order.empty()) {
    // The order is the start's (a warm start's); a checkpoint's theta would give another one.
    throw std::invalid_argument(fmt::format(
        "serial_order = value orders the states by the solve's start, which a resume after {} "
        "sweeps no longer has, and this one does not carry its order (SolveStart::value_order; a "
        "checkpoint keeps it): start the solve again from its warm start",
        start.iterations));
  }
  if (!start.value_order.empty()) {
    if (!by_value) {
      throw std::invalid_argument(fmt::format(
          "a start with a value order is a serial_order = value solve's; this one is {} in the "
          "{} order",
          to_string(variant), to_string(options.serial_order)));
    }
    check_visit_order(start.value_order, table.states());
  }
  using Clock = std::chrono::steady_clock;
  const auto began = Clock::now();  // the value order's sort is part of the solve
  SerialVisit visit;
  if (by_value) {
    if (start.theta.empty()) {
      logger()->warn(
          "serial_order = value orders the states by the solve's start, and this one starts from "
          "theta_0 = 0: every state ties, and the order is the index order (give a warm start)");
    }
    visit.states =
        !start.value_order.empty()
            ? std::vector<std::int32_t>(start.value_order.begin(), start.value_order.end())
            : value_order(start.theta, table.states(), table.actions(),
                          value_slices(shape, table.states()));
  } else if (serial && options.serial_order != SerialOrder::c) {
    if (shape == nullptr) {
      throw std::invalid_argument(
          "the serial variant's MATLAB order needs the grid's shape: solve a CompiledModel");
    }
    visit = serial_visit(options.serial_order, *shape);
  }
  const kernels::VisitOrder order{visit.states, visit.actions};
  const auto view = table.view();
  const std::size_t m = table.actions();
  constexpr bool kStencil = std::is_same_v<Table, StencilTable>;
  const bool jacobi = !serial && !block;
  if (options.certificate == Certificate::span && variant != Variant::parallel) {
    throw std::invalid_argument(fmt::format(
        "certificate = span holds for the parallel variant only (Jacobi with the paper's rule, "
        "which commutes with adding a constant), not for {}: use certificate = contraction",
        to_string(variant)));
  }
  // The Gauss-Seidel variants keep their row order whatever is asked (their counts depend on it).
  if ((options.sweep_order == SweepOrder::cells || options.sweep_order == SweepOrder::split9) &&
      jacobi && !kStencil) {
    throw std::invalid_argument(fmt::format(
        "sweep order {} needs the stencil layout; this table is CSR (compile with --layout "
        "stencil or auto)",
        to_string(options.sweep_order)));
  }
  bool split9_fits = false;
  if constexpr (kStencil) {
    split9_fits = kernels::preferred_theta_layout(view, m) == kernels::ThetaLayout::split9;
  }
  if (options.sweep_order == SweepOrder::split9 && jacobi && !split9_fits) {
    bool fits = false;
    if constexpr (kStencil) fits = kernels::split9_fits(view, m);
    throw std::invalid_argument(
        fits ? std::string("sweep order split9: ") + kernels::kNoSplit9
             : std::string("sweep order split9 needs 9 actions, 3 to 8 dimensions, a last stride "
                           "of 1 and no row across a periodic seam"));
  }

  SolveResult result;
  result.variant = variant;
  result.options = options;
  if (by_value) result.value_order = visit.states;
  result.states = table.states();
  result.actions = m;
  // Recorded: the threads that run. Block Gauss-Seidel's blocks are the threads asked for, so
  // that its result does not depend on the machine's cores.
  const int asked = serial ? 1 : detail::resolve_threads(options.threads);
  result.threads = serial ? 1 : detail::threads_that_run(options.threads);

  // The sweep plan (fuzzyq/sweep_plan.hpp). Only a Jacobi variant over a stencil table has
  // bodies to choose from; all give the same bits, so the choice is free to follow the clock.
  SweepPlan& plan = result.plan;
  plan.cpu_target = kernels_cpu_target();
  const bool choice = kStencil && jacobi;
  int body = detail::kRows;
  std::optional<detail::PlanTrials> trials;
  bool may_measure = false;
  if (!choice) {
    plan.body = serial ? "gauss-seidel" : block ? "block-gauss-seidel" : "rows";
    plan.decided_by = "only";
    plan.why = kStencil ? "one body for this variant" : "one body for a CSR table";
  } else if (options.sweep_order != SweepOrder::automatic) {
    body = options.sweep_order == SweepOrder::cells    ? detail::kCells
           : options.sweep_order == SweepOrder::split9 ? detail::kSplit9
                                                       : detail::kRows;
    plan.decided_by = "option";
    plan.why = fmt::format("sweep_order = {}", to_string(options.sweep_order));
  } else if (const auto known = options.plan == PlanMode::automatic
                                    ? recall_plan(wisdom_key(result, plan, view, m, rule))
                                    : std::nullopt;
             known && (known->body != "split9" || split9_fits)) {
    body = known->body == "cells"    ? detail::kCells
           : known->body == "split9" ? detail::kSplit9
                                     : detail::kRows;
    plan.decided_by = "wisdom";
    plan.why = "measured before on this CPU for a table of this shape (fuzzyq/plan_wisdom.hpp)";
    plan.measured = known->measured;
  } else {
    const bool wide = kernels::cell_sweep_is_wide();
    body = detail::estimated_body(view_terms(view, 1), m, wide, split9_fits, options.max_iter);
    plan.decided_by = "estimate";
    plan.why = fmt::format("{} corner x action terms per row, cell sweep {}{}", view_terms(view, m),
                           wide ? "with AVX-512" : "without AVX-512",
                           options.max_iter < detail::kCellsFromMaxIter
                               ? fmt::format(", at most {} sweeps (the cells pay from {})",
                                             options.max_iter, detail::kCellsFromMaxIter)
                               : std::string());
    may_measure = options.plan != PlanMode::estimate;
  }

  // The sweeps work on 64-byte aligned buffers in the body's theta layout (split9 for the split9
  // body, and for the Gauss-Seidel variants over a stencil with 9 actions: docs/PERFORMANCE.md);
  // the result is converted to row-major at the end. theta_0 = 0 (Algorithms 1 and 2, line 1) is
  // the same in every layout.
  const auto layout_of = [&](int b) {
    if constexpr (kStencil) {
      if (!choice) return kernels::preferred_theta_layout(view, m);
      if (b == detail::kSplit9) return kernels::ThetaLayout::split9;
    }
    return kernels::ThetaLayout::row_major;
  };
  kernels::ThetaLayout layout = layout_of(body);
  // Block Gauss-Seidel has one block per thread asked for, and at most one per state.
  const std::size_t blocks = std::min<std::size_t>(static_cast<std::size_t>(asked), table.states());
  if (is_block(variant)) result.blocks = static_cast<int>(blocks);
  const std::vector<std::int32_t> block_order =
      block && by_value ? order_within_blocks(visit.states, blocks) : std::vector<std::int32_t>{};
  detail::AlignedBuffer theta(table.rows());
  detail::AlignedBuffer spare(serial ? 0 : table.rows());
  if (!start.theta.empty()) kernels::to_theta_layout(layout, m, start.theta, theta.span());
  kernels::CellTable cell_table;
  // Makes body b the one that sweeps: its cell table built, theta moved into its layout.
  const auto use_body = [&](int b) {
    if constexpr (kStencil) {
      if (b == detail::kCells && cell_table.rows == 0) {
        const auto built = Clock::now();
        cell_table = kernels::build_cell_table(view, m);
        logger()->debug(
            "{}: {} rows in {} cell groups ({:.2f} rows per group, {:.1f} MiB) in {:.3f} s",
            to_string(variant), cell_table.rows, cell_table.groups(), cell_table.rows_per_group(),
            static_cast<double>(cell_table.bytes()) / (1024.0 * 1024.0),
            std::chrono::duration<double>(Clock::now() - built).count());
      }
      const kernels::ThetaLayout to = layout_of(b);
      if (to != layout) {
        if (to == kernels::ThetaLayout::row_major) {
          kernels::from_theta_layout(layout, m, theta.span(), spare.span());
        } else {
          kernels::to_theta_layout(to, m, theta.span(), spare.span());
        }
        theta.swap(spare);
        layout = to;
      }
    }
    body = b;
  };

  // The iterate in the caller's layout, for observers (checkpoints).
  const auto current_theta = [&] {
    std::vector<double> out(table.rows());
    kernels::from_theta_layout(layout, m, theta.span(), out);
    return out;
  };
  // One sweep of the chosen algorithm. The Jacobi and block ones double-buffer theta, so a stop
  // request may abandon them half-way (SweepCanceller). The serial one updates theta in place: with
  // a stop request, a sweep that may take longer than kWholeSweepSeconds keeps a copy of its start
  // and runs in slices of its visit order, asking between slices, and a stop puts the copy back.
  // A shorter one runs whole: the copy would cost about 4% of a sweep, for a wait below 0.1 s.
  detail::SweepCanceller canceller(stop);
  detail::AlignedBuffer before(serial && stop ? table.rows() : 0);
  std::vector<std::int32_t> every_state;
  if (serial && stop && order.states.empty()) {
    every_state.resize(table.states());
    std::iota(every_state.begin(), every_state.end(), 0);
  }
  constexpr double kWholeSweepSeconds = 0.1;
  std::size_t length = std::max<std::size_t>(1, 4096 / m);  // states per slice, kept across sweeps
  double last_sweep = kWholeSweepSeconds;                   // the first is sliced
  const auto in_slices = [&](const auto& sweep_part) -> std::optional<double> {
    const auto sweep_began = Clock::now();
    const auto timed = [&](double change) {
      last_sweep = std::chrono::duration<double>(Clock::now() - sweep_began).count();
      return change;
    };
    if (!stop || last_sweep < kWholeSweepSeconds) return timed(sweep_part(order));
    std::copy(theta.span().begin(), theta.span().end(), before.span().begin());
    const std::span<const std::int32_t> states = order.states.empty() ? every_state : order.states;
    // Slices of about 20 ms, from a first one of about 4096 rows, so that a stop waits that long
    // at most.
    constexpr double kSliceSeconds = 0.02;
    std::size_t at = 0;
    double change = 0.0;
    while (at < states.size()) {
      if (stop()) {
        std::copy(before.span().begin(), before.span().end(), theta.span().begin());
        return std::nullopt;
      }
      const std::size_t n = std::min(length, states.size() - at);
      const auto began = Clock::now();
      change =
          std::max(change, sweep_part(kernels::VisitOrder{states.subspan(at, n), order.actions}));
      const double took = std::chrono::duration<double>(Clock::now() - began).count();
      at += n;
      const double scale = took > 0.0 ? std::clamp(kSliceSeconds / took, 0.5, 2.0) : 2.0;
      length = std::max<std::size_t>(1, static_cast<std::size_t>(static_cast<double>(n) * scale));
    }
    return timed(change);
  };
  const auto double_buffered = [&](const auto& sweep_into_spare) -> std::optional<double> {
    double change = 0.0;
    if (!canceller.run([&] { change = sweep_into_spare(); })) return std::nullopt;
    theta.swap(spare);
    return change;
  };
  const auto sweep = [&]() -> std::optional<double> {
    if (block) {
      return double_buffered([&] {
        if constexpr (kStencil) {
          return kernels::block_gauss_seidel_sweep(view, m, options.gamma, theta.span(),
                                                   spare.span(), blocks, layout, rule, block_order);
        } else {
          return kernels::block_gauss_seidel_sweep(view, m, options.gamma, theta.span(),
                                                   spare.span(), blocks, rule, block_order);
        }
      });
    }
    if constexpr (kStencil) {
      if (serial) {
        return in_slices([&](const kernels::VisitOrder& part) {
          return kernels::gauss_seidel_sweep(view, m, options.gamma, theta.span(), layout, part,
                                             rule);
        });
      }
      return double_buffered([&] {
        return body == detail::kCells ? kernels::jacobi_sweep(cell_table, options.gamma,
                                                              theta.span(), spare.span(), rule)
                                      : kernels::jacobi_sweep(view, m, options.gamma, theta.span(),
                                                              spare.span(), layout, rule);
      });
    } else {
      if (serial) {
        return in_slices([&](const kernels::VisitOrder& part) {
          return kernels::gauss_seidel_sweep(view, m, options.gamma, theta.span(), part, rule);
        });
      }
      return double_buffered([&] {
        return kernels::jacobi_sweep(view, m, options.gamma, theta.span(), spare.span(), rule);
      });
    }
  };

  SweepLoop loop;
  if (options.certificate == Certificate::span) {
    loop.terminal_rows = std::any_of(view.terminal.begin(), view.terminal.end(),
                                     [](std::uint8_t t) { return t != 0; });
    // After a sweep, spare holds the iterate before it, in theta's layout.
    loop.change_range = [&] { return detail::change_range(theta.span(), spare.span()); };
  }
  loop.sweep = sweep;
  loop.stop_requested = stop;
  loop.theta = current_theta;
  loop.before_sweep = [&](int swept) {
    if (swept == 0) use_body(body);
    if (trials) {
      if (const auto next = trials->next()) use_body(*next);
    }
  };
  loop.after_sweep = [&](int swept, double change, double took, bool converged) {
    if (trials && trials->next()) {
      trials->record(took);
      if (trials->decided()) {
        use_body(trials->winner());
        if (body != detail::kCells) cell_table = {};  // its memory back
        plan.decided_by = "measure";
        const auto untried = plan.why.find("; cells not tried");
        plan.why = "the fastest by its best sweep, timed on the solve's own sweeps 2 to " +
                   std::to_string(result.iterations) +
                   (untried == std::string::npos ? std::string() : plan.why.substr(untried));
        plan.measured = trials->timings();
        remember_plan(wisdom_key(result, plan, view, m, rule),
                      {detail::body_name(body), plan.measured});
      }
    } else if (may_measure && swept == 1 && !converged) {
      // After the first sweep (untimed: it touches the buffers first) the candidates are timed
      // when the solve is long enough to pay for it.
      const int left = detail::estimated_sweeps_left(change, stop_delta(options), options.gamma,
                                                     options.max_iter - result.iterations);
      logger()->debug("{}: about {} sweeps left after the first (the planner's estimate)",
                      to_string(variant), left);
      const bool always = options.plan == PlanMode::measure;
      std::vector<int> others;
      if (always || left >= detail::kMeasureRowsFromSweeps) {
        others.push_back(detail::kRows);
        if (split9_fits) others.push_back(detail::kSplit9);
      }
      if (always || body == detail::kCells || left >= detail::kMeasureCellsFromSweeps)
        others.push_back(detail::kCells);
      if (others.empty() || (others.size() == 1 && others[0] == body)) {
        plan.why += left >= detail::kMeasureRowsFromSweeps
                        ? fmt::format(
                              "; not measured: the only other order is the cells, and about {} "
                              "sweeps left are fewer than the {} that would pay for building "
                              "them",
                              left, detail::kMeasureCellsFromSweeps)
                        : fmt::format(
                              "; not measured: about {} sweeps left, fewer than the {} that "
                              "would pay for timing another order",
                              left, detail::kMeasureRowsFromSweeps);
      } else {
        if (!always && body != detail::kCells && left < detail::kMeasureCellsFromSweeps) {
          plan.why += fmt::format(
              "; cells not tried: about {} sweeps left, fewer than the {} "
              "that would pay for building them",
              left, detail::kMeasureCellsFromSweeps);
        }
        trials.emplace(body, others);
      }
    }
  };
  detail::run_with_threads(result.threads,
                           [&] { run_sweep_loop(result, start, observer, loop, began); });
  if (trials && !trials->decided()) {
    plan.decided_by = "measure";
    plan.why = "the solve ended during the trials; the body of its last sweep";
    plan.measured = trials->timings();
  }
  plan.body = choice ? detail::body_name(body) : plan.body;
  plan.layout = layout == kernels::ThetaLayout::split9 ? "split9" : "row-major";
  result.options.sweep_order = !choice                   ? SweepOrder::rows
                               : body == detail::kCells  ? SweepOrder::cells
                               : body == detail::kSplit9 ? SweepOrder::split9
                                                         : SweepOrder::rows;
  kernels::resize_on_huge_pages(result.theta, table.rows());
  kernels::from_theta_layout(layout, m, theta.span(), result.theta);
  // The span certificate's midpoint, unless theta is a finished span solve's start as it was.
  if (result.iterations > start.iterations && result.span.shift != 0.0) {
    for (double& x : result.theta) x += result.span.shift;
  }
  check_finite_theta(result, result.theta);
  result.seconds = std::chrono::duration<double>(Clock::now() - began).count();
  return result;
}

}  // namespace

SolveStart continue_from(const SolveResult& r) {
  SolveStart start{r.theta, r.iterations, r.deltas};
  if (r.options.certificate == Certificate::span && r.converged()) start.span = r.span;
  start.value_order = r.value_order;
  return start;
}

SolveResult solve(const CompiledModel& model, Variant variant, const SolverOptions& options,
                  const IterationObserver& observer, const SolveStart& start,
                  const StopRequest& stop) {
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
  return {first_fastest(shape.states), first_fastest(shape.actions)};
}

}  // namespace fuzzyq

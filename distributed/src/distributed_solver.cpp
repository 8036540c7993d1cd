// SPDX-License-Identifier: MIT
// The distributed solver: compile the rank's rows, plan the halo, then run the single-process
// solver's iteration loop (fuzzyq/sweep_loop.hpp) over a sweep that exchanges the ghost rows
// (Jacobi: while the rows that read no ghost are swept), sweeps, and agrees on delta with one
// allreduce.
#include <fmt/format.h>
#include <mpi.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <thread>

#include "fuzzyq/distributed.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/kernels/expected_stencil_view.hpp"
#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"
#include "fuzzyq/log.hpp"
#include "fuzzyq/sweep_loop.hpp"
#include "fuzzyq/sweep_plan.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "halo_exchange.hpp"
#include "local_table.hpp"

namespace fuzzyq::distributed {

StateBlock state_block(std::size_t states, int ranks, int rank) noexcept {
  const auto k = static_cast<std::size_t>(rank), n = static_cast<std::size_t>(ranks);
  return {k * states / n, (k + 1) * states / n};
}

Variant variant_on(Variant variant, int ranks) noexcept {
  if (ranks == 1 || sweep_of(variant) == Sweep::jacobi) return variant;
  return variant_of(Sweep::block_gauss_seidel, rule_of(variant));
}

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::size_t peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;
}

// The threads of each rank when none are given: the node's cores shared by its ranks.
int default_threads(MPI_Comm comm) {
  MPI_Comm node;
  MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int on_node = 1;
  MPI_Comm_size(node, &on_node);
  MPI_Comm_free(&node);
  const int cores = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  return std::max(1, cores / on_node);
}

}  // namespace

DistributedResult solve_distributed(MPI_Comm comm, const Problem& problem, Variant variant,
                                    const SolverOptions& options, const DistributedOptions& how,
                                    const IterationObserver& observer, const SolveStart& start) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const std::size_t states = problem.partition.size(), m = problem.actions.size();
  const bool jacobi = sweep_of(variant) == Sweep::jacobi;
  const kernels::RowRule rule = rule_of(variant);
  // Every rank checks the same things and so refuses together (the start is checked after the
  // compile, with the other checks that may fail on one rank only).
  validate(options);
  if (states < static_cast<std::size_t>(ranks)) {
    throw std::invalid_argument(
        fmt::format("{} ranks for {} states: every rank needs at least one state", ranks, states));
  }
  if (is_serial(variant) && options.serial_order != SerialOrder::c && ranks > 1) {
    throw std::invalid_argument(
        "the serial variant on several ranks sweeps in C order only (its blocks are contiguous "
        "in it); its MATLAB order runs on one rank");
  }
  if (is_block(variant) && options.serial_order != SerialOrder::c) {
    throw std::invalid_argument(
        "block Gauss-Seidel under mpirun sweeps its blocks in row order only (c)");
  }
  if (is_serial(variant) && options.serial_order == SerialOrder::value) {
    throw std::invalid_argument(
        "the distributed serial variant sweeps in the c or matlab order; serial_order = value "
        "runs in one process (fuzzyq/value_order.hpp)");
  }
  // A stochastic model (several disturbance nodes a row) sweeps its expected rows: the paper's
  // rule only, row-major.
  const std::size_t nodes = noise_nodes(problem.model->noise()).count();
  const bool stochastic = nodes > 1;
  if (stochastic && rule == kernels::RowRule::self) {
    throw std::invalid_argument(fmt::format(
        "{} is not defined for a stochastic model: the self rule solves a row's own term in "
        "closed form, which the maximum inside the expectation over the {} disturbance nodes "
        "does not allow; use parallel, serial or block-gs",
        to_string(variant), nodes));
  }
  if (stochastic && options.sweep_order == SweepOrder::split9) {
    throw std::invalid_argument(
        "sweep order split9: under mpirun a stochastic table's rows run row-major (sweep order "
        "rows or auto)");
  }
  if (how.threads < 0 || how.threads > kMaxThreads) {
    throw std::invalid_argument(
        fmt::format("threads = {} is outside 0 to {} (0: all cores)", how.threads, kMaxThreads));
  }
  const int threads = how.threads == 0 ? default_threads(comm) : how.threads;
  const Layout layout = how.layout.value_or(auto_layout(problem));

  std::vector<StateBlock> blocks;
  for (int k = 0; k < ranks; ++k) blocks.push_back(state_block(states, ranks, k));
  const StateBlock own = blocks[static_cast<std::size_t>(rank)];
  // oneTBB runs as many threads as asked, even above the cores (as the command line does).
  const tbb::global_control cap(tbb::global_control::max_allowed_parallelism,
                                static_cast<std::size_t>(threads));
  tbb::task_arena arena(threads);

  RankReport report;
  report.rank = rank;
  report.threads = threads;
  auto t0 = Clock::now();
  detail::LocalTable table;
  on_every_rank(comm, [&] {
    check_start(start, own.size() * m);
    arena.execute([&] { table = detail::compile_local(problem, layout, own, threads); });
  });
  on_every_rank(comm, [&] { detail::report_bounds(problem, table, how.strict_bounds, comm); });
  report.compile_seconds = since(t0);
  // The split9 layout where one process would take it (9 actions, 3 to 8 dimensions, no row
  // across a periodic seam) for the Jacobi variants: the fastest row order there, and the same
  // bits (kernels/jacobi_sweep.hpp). `--sweep-order rows` keeps theta row-major; split9 asked of
  // a table it does not fit is refused, as one process refuses it.
  // A stochastic table's sub-rows have the row-major bodies only.
  const auto theta_layout =
      jacobi && table.stencil && !stochastic && options.sweep_order != SweepOrder::rows
          ? kernels::preferred_theta_layout(table.stencil_view(), m)
          : kernels::ThetaLayout::row_major;
  const bool split9 = theta_layout == kernels::ThetaLayout::split9;
  on_every_rank(comm, [&] {
    if (options.sweep_order == SweepOrder::split9 && jacobi && !split9) {
      throw std::invalid_argument(
          "sweep order split9 needs the stencil layout with 9 actions, 3 to 8 dimensions and no "
          "row across a periodic seam");
    }
  });
  detail::HaloExchange halo(comm, table, blocks, theta_layout);
  report.states = own.size();
  report.ghost_states = table.ghosts.size();
  report.rows = table.rows();
  report.interior_rows = table.interior_end - table.interior_begin;
  report.stencil = table.stencil;
  report.theta_states = table.theta_states();
  report.table_bytes = table.bytes();
  report.halo_bytes = halo.bytes_per_exchange();
  report.messages = halo.messages_per_exchange();
  if (rank == 0) {
    logger()->info(
        "distributed over {} ranks x {} threads: rank 0 holds {} states and {} ghosts, "
        "{} rows ({} form, {:.1f} MiB), {} halo bytes per sweep",
        ranks, threads, own.size(), table.ghosts.size(), table.rows(),
        table.stencil ? "stencil" : "csr", static_cast<double>(table.bytes()) / 1048576.0,
        halo.bytes_per_exchange());
  }

  // theta as the table numbers it (own_offset(), ghost_row()): the ghosts' rows are filled by
  // every sweep's exchange before they are read, so a start gives the own rows only. The kernels
  // see theta from the first own state's row (the stencil form reads below it).
  // In split9 a state's values sit in two places: at() says where, and own_theta() gathers the
  // own rows back into the row-major order everything outside the sweep reads.
  std::vector<double> theta(table.theta_states() * m, 0.0), next(theta.size(), 0.0);
  const std::size_t own_at = table.own_offset() * m;
  const auto at = [&](std::size_t s, std::size_t a) {
    return kernels::theta_position(theta_layout, table.theta_states(), m, s, a);
  };
  for (std::size_t i = 0; i < own.size() && !start.theta.empty(); ++i) {
    for (std::size_t a = 0; a < m; ++a)
      theta[at(table.own_offset() + i, a)] = start.theta[i * m + a];
  }
  const auto own_theta = [&] {
    std::vector<double> rows(own.size() * m);
    for (std::size_t i = 0; i < own.size(); ++i) {
      for (std::size_t a = 0; a < m; ++a) rows[i * m + a] = theta[at(table.own_offset() + i, a)];
    }
    return rows;
  };
  report.theta_bytes = 2 * theta.size() * sizeof(double);
  const bool float_weights = layout == Layout::csr_float;
  const auto view = table.view();
  const auto view_float = table.view_float();
  const auto stencil = table.stencil_view();
  const auto expected = table.expected_view();
  const auto from_own = [&](std::vector<double>& buffer) {
    return std::span<double>(buffer).subspan(own_at);
  };
  // On one rank the local table is the whole one, in global state order: the serial variant's
  // MATLAB order applies as on one process.
  const SerialVisit visit = is_serial(variant) && ranks == 1
                                ? serial_visit(options.serial_order, grid_shape(problem))
                                : SerialVisit{};
  const kernels::VisitOrder order{visit.states, visit.actions};
  const auto jacobi_rows = [&](kernels::RowRange rows) {
    if (split9) {
      return kernels::jacobi_sweep_split9_window(stencil, options.gamma, theta, next,
                                                 table.theta_states(), table.own_offset(), rows,
                                                 rule);
    }
    const std::span<const double> now = from_own(theta);
    const std::span<double> into = from_own(next);
    if (stochastic) return kernels::jacobi_sweep(expected, m, options.gamma, now, into, rows);
    if (table.stencil)
      return kernels::jacobi_sweep(stencil, m, options.gamma, now, into, rows, rule);
    return float_weights
               ? kernels::jacobi_sweep(view_float, m, options.gamma, now, into, rows, rule)
               : kernels::jacobi_sweep(view, m, options.gamma, now, into, rows, rule);
  };
  const auto gauss_seidel = [&] {
    const std::span<double> now = from_own(theta);
    if (stochastic) return kernels::gauss_seidel_sweep(expected, m, options.gamma, now, order);
    if (table.stencil) {
      return kernels::gauss_seidel_sweep(stencil, m, options.gamma, now,
                                         kernels::ThetaLayout::row_major, order, rule);
    }
    return float_weights
               ? kernels::gauss_seidel_sweep(view_float, m, options.gamma, now, order, rule)
               : kernels::gauss_seidel_sweep(view, m, options.gamma, now, order, rule);
  };
  // split9 sweeps whole states: the interior rows shrunk to the states they cover.
  const std::size_t per_state = split9 ? m : 1;
  const std::size_t interior_begin = (table.interior_begin + per_state - 1) / per_state * per_state;
  const std::size_t interior_end =
      std::max(interior_begin, table.interior_end / per_state * per_state);
  // One sweep of the rank's rows, then one allreduce for the change over all ranks (a rank whose
  // change is not finite sends infinity, so every rank fails together in the loop).
  const auto sweep = [&]() -> double {
    halo.start(theta);
    double local = 0.0;
    if (jacobi) {
      // The rows that read no ghost while the ghosts are in flight, then the rest.
      auto c0 = Clock::now();
      local = jacobi_rows({interior_begin, interior_end});
      report.compute_seconds += since(c0);
      report.wait_seconds += halo.finish();
      c0 = Clock::now();
      local = std::max(
          {local, jacobi_rows({0, interior_begin}), jacobi_rows({interior_end, table.rows()})});
      report.compute_seconds += since(c0);
      theta.swap(next);
    } else {
      // In place within the rank, reading the ghosts as the last exchange left them.
      report.wait_seconds += halo.finish();
      const auto c0 = Clock::now();
      local = gauss_seidel();
      report.compute_seconds += since(c0);
    }
    if (!std::isfinite(local)) local = std::numeric_limits<double>::infinity();
    double change = 0.0;
    const auto r0 = Clock::now();
    MPI_Allreduce(&local, &change, 1, MPI_DOUBLE, MPI_MAX, comm);
    report.reduce_seconds += since(r0);
    return change;
  };

  DistributedResult out;
  SolveResult& result = out.result;
  result.variant = variant_on(variant, ranks);
  result.options = options;
  result.options.threads = how.threads;
  result.options.sweep_order = split9 ? SweepOrder::split9 : SweepOrder::rows;
  result.states = states;
  result.actions = m;
  result.threads = threads;
  result.blocks = is_block(result.variant) ? ranks : 0;
  result.plan.body = jacobi       ? std::string(to_string(result.options.sweep_order))
                     : ranks == 1 ? "gauss-seidel"
                                  : "block-gauss-seidel";
  result.plan.layout = split9 ? "split9" : "row-major";
  result.plan.decided_by = "only";
  result.plan.why = split9 ? "the distributed solver sweeps its own stencil rows over a window of "
                             "theta in the split9 layout (9 actions, 3 to 8 dimensions)"
                    : stochastic    ? "the distributed solver sweeps its own stochastic rows (the "
                                      "expectation over their sub-rows) over a window of theta"
                    : table.stencil ? "the distributed solver sweeps its own stencil rows over a "
                                      "window of theta"
                                    : "the distributed solver sweeps its local CSR rows";
  result.plan.cpu_target = kernels_cpu_target();

  SweepLoop loop;
  loop.sweep = sweep;
  loop.theta = own_theta;
  // A stop asked on any rank (a signal reaches the ranks at different sweeps) stops all of them
  // after the same sweep.
  loop.agree_stop = [&](bool mine) {
    int wish = mine ? 1 : 0, any = 0;
    MPI_Allreduce(&wish, &any, 1, MPI_INT, MPI_MAX, comm);
    return any != 0;
  };
  const auto solve_start = Clock::now();
  arena.execute([&] { run_sweep_loop(result, start, observer, loop, solve_start); });
  result.seconds = since(solve_start);
  // Everything that was neither sweeping nor reducing: packing, posting and waiting.
  report.exchange_seconds =
      std::max(0.0, result.seconds - report.compute_seconds - report.reduce_seconds);
  // Each rank checks its own rows; the first failing rank speaks for all.
  out.own = own;
  out.own_theta = own_theta();
  on_every_rank(comm, [&] { check_finite_theta(result, out.own_theta, own.begin); });
  report.peak_rss_bytes = peak_rss_bytes();
  if (rank == 0) out.ranks.resize(static_cast<std::size_t>(ranks));
  MPI_Gather(&report, sizeof(RankReport), MPI_BYTE, out.ranks.data(), sizeof(RankReport), MPI_BYTE,
             0, comm);
  return out;
}

std::vector<double> gather_theta(MPI_Comm comm, const DistributedResult& solved) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const std::size_t m = solved.result.actions, states = solved.result.states;
  std::vector<int> counts(static_cast<std::size_t>(ranks)), displs(static_cast<std::size_t>(ranks));
  for (int k = 0; k < ranks; ++k) {
    const StateBlock b = state_block(states, ranks, k);
    counts[static_cast<std::size_t>(k)] = static_cast<int>(b.size() * m);
    displs[static_cast<std::size_t>(k)] = static_cast<int>(b.begin * m);
  }
  std::vector<double> theta(rank == 0 ? states * m : 0);
  MPI_Gatherv(solved.own_theta.data(), static_cast<int>(solved.own_theta.size()), MPI_DOUBLE,
              theta.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, comm);
  return theta;
}

}  // namespace fuzzyq::distributed

// SPDX-License-Identifier: MIT
#include "fuzzyq/transition_compiler.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "thread_arena.hpp"

namespace fuzzyq {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

TransitionTable compile_transitions(const Problem& problem, const CompileOptions& options) {
  validate(problem);
  const Model& model = *problem.model;
  const ProductPartition& part = problem.partition;
  const std::size_t d = part.dims();
  const std::size_t m = problem.actions.size();
  const std::size_t rows = part.size() * m;
  const std::size_t width = part.max_nonzeros();

  spdlog::info("compiling {}: {} states x {} actions = {} rows, at most {} entries per row",
               problem.name, part.size(), m, rows, width);
  const auto start = Clock::now();

  // Pass 1 calls the model and keeps only the next states; pass 2 turns them into memberships
  // straight into the final arrays. That avoids a rows x 2^d scratch table, which at 32M rows
  // would be larger than the result.
  std::vector<double> next_states(rows * d);
  std::vector<double> reward(rows);
  std::vector<std::uint8_t> terminal(rows);
  std::vector<std::uint64_t> row_ptr(rows + 1, 0);
  constexpr std::size_t kGrain = 1024;

  // Progress from whichever worker finishes a block, at most twice a second, one at a time.
  std::atomic<std::size_t> done{0};
  std::mutex report_mutex;
  double last_report = 0.0;
  const auto report = [&](std::size_t rows_done) {
    if (!options.on_progress) return;
    const std::unique_lock lock(report_mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;
    const double now = seconds_since(start);
    if (now - last_report < 0.5 && rows_done < rows) return;
    last_report = now;
    options.on_progress({rows_done, rows, now});
  };

  detail::run_with_threads(options.threads, [&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, kGrain),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        std::vector<double> x(d), u(problem.actions.dims());
                        std::vector<std::int32_t> idx(width);
                        std::vector<double> deg(width);
                        for (std::size_t r = range.begin(); r != range.end(); ++r) {
                          part.center(r / m, x);
                          problem.actions.action(r % m, u);
                          std::span<double> next(next_states.data() + r * d, d);
                          const StepOutcome out = model.step(x, u, next);
                          for (double v : next) {
                            if (!std::isfinite(v)) {
                              throw std::runtime_error(fmt::format(
                                  "model '{}' returned a non-finite next state {} for state {} "
                                  "(center [{}]) and action {} ([{}])",
                                  problem.name, fmt::join(next, ", "), r / m, fmt::join(x, ", "),
                                  r % m, fmt::join(u, ", ")));
                            }
                          }
                          if (!std::isfinite(out.reward)) {
                            throw std::runtime_error(fmt::format(
                                "model '{}' returned reward {} for state {} and action {}",
                                problem.name, out.reward, r / m, r % m));
                          }
                          reward[r] = out.reward;
                          terminal[r] = out.terminal ? 1 : 0;
                          row_ptr[r + 1] = part.membership(next, idx, deg);
                        }
                        report(done.fetch_add(range.size()) + range.size());
                      });
  });

  if (options.on_progress) options.on_progress({rows, rows, seconds_since(start)});

  // Row lengths to offsets.
  for (std::size_t r = 0; r < rows; ++r) row_ptr[r + 1] += row_ptr[r];
  const std::size_t nnz = row_ptr[rows];
  std::vector<std::int32_t> col(nnz);
  std::vector<double> weight(nnz);

  detail::run_with_threads(options.threads, [&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, rows, kGrain),
        [&](const tbb::blocked_range<std::size_t>& range) {
          // membership() uses its whole 2^d buffer while it works, so it writes to
          // scratch and only the row's own entries are copied out.
          std::vector<std::int32_t> idx(width);
          std::vector<double> deg(width);
          for (std::size_t r = range.begin(); r != range.end(); ++r) {
            const std::size_t n =
                part.membership(std::span<const double>(next_states.data() + r * d, d), idx, deg);
            std::copy_n(idx.begin(), n, col.begin() + static_cast<std::ptrdiff_t>(row_ptr[r]));
            std::copy_n(deg.begin(), n, weight.begin() + static_cast<std::ptrdiff_t>(row_ptr[r]));
          }
        });
  });
  TransitionTable table(part.size(), m, std::move(row_ptr), std::move(col), std::move(weight),
                        std::move(reward), std::move(terminal));
  spdlog::info("compiled {} rows, {} entries ({:.2f} per row), {:.1f} MiB, in {:.3f} s", rows, nnz,
               static_cast<double>(nnz) / static_cast<double>(rows),
               static_cast<double>(table.bytes()) / (1024.0 * 1024.0), seconds_since(start));
  return table;
}

}  // namespace fuzzyq

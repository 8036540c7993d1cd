// SPDX-License-Identifier: MIT
// run_solve_job (fuzzyq/solve_job.hpp): a plan run from the memory check to its results.
#include "fuzzyq/solve_job.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/logger.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "fuzzyq/checkpoint_files.hpp"
#include "fuzzyq/checkpoint_recorder.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/job_starts.hpp"
#include "fuzzyq/log.hpp"
#include "fuzzyq/memory.hpp"
#include "fuzzyq/plan_wisdom_file.hpp"
#include "fuzzyq/solve_option_table.hpp"
#include "fuzzyq/table_files.hpp"

namespace fuzzyq {

namespace {

double seconds_since(std::chrono::steady_clock::time_point began) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
}

// The table: the one given, read from job.table_file, or compiled.
std::shared_ptr<const CompiledModel> table_of(const Problem& problem, const SolveJob& job) {
  if (job.table) return job.table;
  if (job.table_file.empty())
    return std::make_shared<const CompiledModel>(compile_model(problem, job.compile));
  try {
    auto t = std::make_shared<const CompiledModel>(read_table(job.table_file, problem));
    logger()->info("loaded the compiled model from {}", job.table_file.string());
    return t;
  } catch (const std::exception&) {
    rethrow_in(option_text(job.front, "table", job.table_file.string()));
  }
}

}  // namespace

SolveJobResult run_solve_job(const Problem& problem, const SolveJob& job) {
  const SolvePlan& plan = job.plan;
  const std::vector<Variant>& variants = plan.variants;
  const SolverOptions& o = plan.options;
  check_starts(problem, plan, job.start, job.front);
  if (!(job.checkpoint_every > 0.0) || !std::isfinite(job.checkpoint_every)) {
    throw std::invalid_argument(fmt::format(
        "{}: must be a positive number of seconds",
        option_text(job.front, "checkpoint_every", fmt::format("{}", job.checkpoint_every))));
  }
  // Read before any work: a wisdom file that is not one is refused before the compile.
  if (!job.wisdom.empty()) {
    try {
      read_plan_wisdom(job.wisdom);
    } catch (const std::exception&) {
      rethrow_in(option_text(job.front, "wisdom", job.wisdom.string()));
    }
  }
  // Refused before anything large is allocated: a table whose every sweep would take minutes, and
  // a job estimated above the limit or the memory available (the coarse grid's solve included).
  check_sweep_terms(problem.partition.size() * problem.actions.size(),
                    problem.partition.max_nonzeros(), problem.actions.size(), o);
  const Layout layout =
      job.table ? job.table->layout() : job.compile.layout.value_or(auto_layout(problem));
  const MemoryNeed need = plan_memory_need(problem, layout, plan);
  // A table given is in memory already: only the rest of the need is still to be allocated.
  const std::size_t held = job.table ? std::min(need.bytes, job.table->bytes()) : 0;
  std::string limit_name(option_name(job.front, "max_memory"));
  if (job.max_memory)
    limit_name += (job.front == FrontEnd::command_line ? " " : " = ") + job.max_memory_text;
  check_memory(need.bytes - held, need.detail, job.max_memory, limit_name);
  logger()->debug("memory: about {:.1f} MiB ({})", need.bytes / 1048576.0, need.detail);

  SolveJobResult out;
  const auto began = std::chrono::steady_clock::now();
  out.table = table_of(problem, job);
  out.compile_seconds = job.table ? 0.0 : seconds_since(began);

  // Where each variant starts, and the threads each runs on (a block variant's are its blocks,
  // which a checkpoint records and its resume must keep).
  JobStarts starts = job_starts(problem, plan, job.start, job.compile, job.stop, job.front,
                                variants, o.threads, 0, problem.partition.size());
  std::vector<int> threads;
  for (Variant v : variants) threads.push_back(checkpoint_threads(v, o));
  if (!job.start.resume.empty()) {
    const std::string origin = option_text(job.front, "resume", job.start.resume.string());
    std::vector<CheckpointEntry> entries;
    try {
      entries = read_checkpoint(job.start.resume, problem, o);
    } catch (const std::exception&) {
      rethrow_in(origin);
    }
    starts.starts =
        checkpoint_starts(entries, variants, threads, origin, option_name(job.front, "threads"));
  }
  out.warm_starts = std::move(starts.records);

  std::vector<std::string> names;
  for (Variant v : variants) names.emplace_back(to_string(v));
  logger()->info("solving {}: {} (gamma {}, {} {}{})", problem.name, fmt::join(names, ", "),
                 o.gamma, o.bound > 0 ? "bound" : "delta", o.bound > 0 ? o.bound : o.delta,
                 std::any_of(variants.begin(), variants.end(), is_serial)
                     ? fmt::format(", serial in {} order", to_string(o.serial_order))
                     : std::string());
  const StopRequest stop = job.stop ? job.stop : StopRequest([] { return false; });
  // Side by side where the threads allow (solve_all): the results are those of solving each alone.
  CheckpointRecorder checkpoints(job.checkpoint, job.checkpoint_every, problem, o, variants,
                                 starts.starts, threads, stop);
  out.results =
      solve_all(*out.table, variants, o, checkpoints.observe(job.progress), starts.starts, stop);
  checkpoints.finish(out.results);  // the last checkpoint, however the solve ended
  out.stopped =
      stop() && std::any_of(out.results.begin(), out.results.end(), [](const SolveResult& r) {
        return r.stop_reason == StopReason::stopped_by_observer;
      });
  if (out.stopped) {
    out.where_stopped = checkpoints.where();
  } else if (!job.wisdom.empty()) {
    write_plan_wisdom(job.wisdom);
  }
  return out;
}

}  // namespace fuzzyq

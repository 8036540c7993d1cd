// SPDX-License-Identifier: MIT
#pragma once

// A solve from its plan to its results, as `fuzzyq solve` and Python's fuzzyq.solve / solve_all
// run it, written once: the memory refused before anything large is allocated, the table compiled
// (or given, or read from a file), where each variant starts (zero, a theta_0 given, a saved
// solution interpolated, a coarser grid solved first, or a checkpoint), the variants solved side
// by side, checkpoints written while they run and once more however they end, and what the sweep
// planner measured kept in the wisdom file. The front ends parse their options into a SolveJob,
// run it and present what it returns; what the solve does is decided by the plan
// (fuzzyq/solve_plan.hpp), and nothing here re-decides it.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/job_starts.hpp"
#include "fuzzyq/solve_option_table.hpp"
#include "fuzzyq/solve_plan.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq {

struct SolveJob {
  // The route (plan_solve's or replay_plan's), its options' threads those the solve runs on
  // (usable_threads').
  SolvePlan plan;
  // How the table is compiled when none is given (threads, layout, strict bounds, warnings, and
  // the stop, which the job sets to `stop`); the coarser grid is compiled the same way.
  CompileOptions compile;
  // The table, compiled already (Python's fuzzyq.Table): no model calls. Or read from
  // table_file (--table), recompiling a sample of rows to check it. Neither: compiled here.
  std::shared_ptr<const CompiledModel> table;
  std::filesystem::path table_file;
  // At most one start given: theta_0, a saved solution or a checkpoint; the plan's warm grid is a
  // start too, and excludes them.
  GivenStart start;
  // Checkpoints: written to `checkpoint` every checkpoint_every seconds and once more however the
  // solve ends; empty: none.
  std::filesystem::path checkpoint;
  double checkpoint_every = 60.0;
  // The sweep planner's measurements, read before any work and written after the solve.
  std::filesystem::path wisdom;
  // Refuse a job estimated above this many bytes (unset: the memory available).
  std::optional<std::size_t> max_memory;
  std::string max_memory_text;              // as given, for the refusal
  IterationObserver progress;               // each sweep of each variant (may be empty)
  StopRequest stop;                         // asked between sweeps and during the compiles
  FrontEnd front = FrontEnd::command_line;  // how messages name the options
};

struct SolveJobResult {
  std::vector<SolveResult> results;                         // one per plan.variants, in their order
  std::vector<std::optional<WarmStartRecord>> warm_starts;  // the same
  std::shared_ptr<const CompiledModel> table;
  double compile_seconds = 0.0;  // compiling or reading the table (0 for a table given)
  // The stop request ended the job: a compile stopped leaves no results; sweeps stopped leave
  // the results where they stopped, and the last checkpoint written (where_stopped says where).
  bool stopped = false;
  std::string where_stopped;
};

// Checks everything a job can refuse before its work (the options' values, the starts given
// together, the wisdom file, the sweep terms and the memory need) and runs it. The exceptions are
// the library's (InputError, IoError, ResourceError, NumericalFailure, std::invalid_argument for
// an option's value), their messages naming the option as `job.front` spells it.
[[nodiscard]] SolveJobResult run_solve_job(const Problem& problem, const SolveJob& job);

}  // namespace fuzzyq

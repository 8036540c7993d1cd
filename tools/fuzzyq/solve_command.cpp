// SPDX-License-Identifier: MIT
#include "solve_command.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <vector>

#include "checkpointer.hpp"
#include "cli_parse.hpp"
#include "fuzzyq/checkpoint_files.hpp"
#include "fuzzyq/checkpoint_recorder.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/job_starts.hpp"
#include "fuzzyq/mat_file.hpp"
#include "fuzzyq/memory.hpp"
#include "fuzzyq/plan_wisdom_file.hpp"
#include "fuzzyq/solution_files.hpp"
#include "fuzzyq/solve_job.hpp"
#include "fuzzyq/solve_option_table.hpp"
#include "fuzzyq/solve_plan.hpp"
#include "fuzzyq/solve_settings.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/table_files.hpp"
#include "fuzzyq/thread_count.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/warm_start.hpp"
#include "logging.hpp"
#include "problem_args.hpp"
#ifdef FUZZYQ_WITH_MPI
#include "solve_distributed.hpp"
#endif

namespace fuzzyq::cli {

namespace {

// The process's peak resident memory so far (Linux reports kilobytes).
std::size_t peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;
}

struct SolveArgs {
  ProblemArgs problem;
  std::optional<std::string> variant;  // unset: the problem file's, else the plan's
  // The options both front ends name alike (fuzzyq/solve_settings.hpp), set by their flags; the
  // variants, the warm grid's counts and the plan are parsed from the texts below.
  SolveSettings settings;
  std::string plan = "auto";     // a sweep planner's mode, or a solution directory to replay
  std::string warm_grid;         // solve this coarser grid first and start from it
  std::filesystem::path wisdom;  // the planner's measurements, read before and kept after
  std::filesystem::path out = "fuzzyq-results";
  bool save_table = false;
  bool mat = false;                  // also DIR/solution.mat
  std::filesystem::path table;       // load instead of compiling
  std::filesystem::path warm_start;  // or start from this saved solution, interpolated
  std::filesystem::path checkpoint;  // write checkpoints here
  double checkpoint_every = 60.0;    // seconds between them
  std::filesystem::path resume;      // continue from this checkpoint
  std::string max_memory;            // empty: the memory available
};

// The variants named: --variant's, else the problem file's; empty: none (the plan's).
std::vector<Variant> named_variants(const std::optional<std::string>& flag,
                                    const ProblemDefinition& def) {
  if (!flag) return def.variants;
  try {
    return parse_variants(*flag);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("--variant {}", e.what()));
  }
}

void print_table(const std::vector<SolveResult>& results,
                 const std::vector<std::optional<WarmStartRecord>>& warm, double compile_s) {
  std::string head = fmt::format("{:<22}", "");
  for (const auto& r : results) head += fmt::format("{:>16}", to_string(r.variant));
  fmt::print("{}\n", head);
  const auto row = [&](const char* name, auto&& cell) {
    std::string line = fmt::format("{:<22}", name);
    for (const auto& r : results) line += fmt::format("{:>16}", cell(r));
    fmt::print("{}\n", line);
  };
  row("iterations", [](const SolveResult& r) { return fmt::format("{}", r.iterations); });
  row("stop reason", [](const SolveResult& r) { return std::string(to_string(r.stop_reason)); });
  row("final delta", [](const SolveResult& r) { return fmt::format("{:.6g}", r.final_delta()); });
  row("bound on error",
      [](const SolveResult& r) { return fmt::format("{:.6g}", r.error_bound()); });
  row("threads", [](const SolveResult& r) { return fmt::format("{}", r.threads); });
  row("compile seconds", [&](const SolveResult&) { return fmt::format("{:.4f}", compile_s); });
  row("solve ns per row", [](const SolveResult& r) {
    return fmt::format("{:.2f}", 1e9 * r.seconds /
                                     (static_cast<double>(r.iterations) *
                                      static_cast<double>(r.states * r.actions)));
  });
  row("solve seconds", [](const SolveResult& r) { return fmt::format("{:.4f}", r.seconds); });
  if (std::any_of(warm.begin(), warm.end(), [](const auto& w) { return w.has_value(); })) {
    std::size_t k = 0;
    row("warm start seconds", [&](const SolveResult&) {
      const auto& w = warm[k++];
      return fmt::format("{:.4f}", w ? w->seconds : 0.0);
    });
  }
}

// Whether --plan names a recorded plan to replay (a solution directory) rather than a mode.
bool replays_plan(const SolveArgs& args) {
  return args.plan != "auto" && args.plan != "estimate" && args.plan != "measure";
}

// What the command line names (fuzzyq/solve_settings.hpp): the flags, --warm-grid's counts parsed,
// and --plan's recorded route read when it names a solution directory.
SolveSettings settings_of(const SolveArgs& args, const ProblemDefinition& def,
                          const std::vector<Variant>& named) {
  SolveSettings s = args.settings;
  s.front = FrontEnd::command_line;
  s.variants = named;
  if (!args.warm_grid.empty())
    s.warm_grid = parse_counts(args.warm_grid, "--warm-grid", def.problem.partition.dims(), 2);
  s.start = !args.resume.empty()       ? SolveRequest::Start::checkpoint
            : !args.warm_start.empty() ? SolveRequest::Start::theta
                                       : SolveRequest::Start::none;
#ifdef FUZZYQ_WITH_MPI
  s.distributed = MpiSession::active();
#endif
  if (!replays_plan(args)) {
    s.plan = args.plan;
    return s;
  }
  const std::filesystem::path path(args.plan);
  const std::filesystem::path dir = path.filename() == "results.json" ? path.parent_path() : path;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw UsageError(fmt::format(
        "--plan '{}' is neither a mode (auto, estimate, measure) nor a solution directory to "
        "replay",
        args.plan));
  }
  try {
    s.replay = recorded_solve_plan(dir);
  } catch (const std::exception&) {
    rethrow_in("--plan");
  }
  s.replay_where = fmt::format("--plan '{}'", args.plan);
  if (s.replay.empty()) {
    throw InputError(fmt::format(
        "{}: its results.json records no solve_plan (an older solution): give its route as flags",
        s.replay_where));
  }
  return s;
}

void log_plan(const SolvePlan& plan) {
  spdlog::info("plan: {} ({})", plan.route,
               plan.decided_by == "goal"     ? "chosen for --bound: no --variant named"
               : plan.decided_by == "replay" ? "replayed from --plan"
                                             : "as named");
  for (const PlanChoice& c : plan.choices)
    spdlog::debug("plan: {} = '{}': {}", c.what, c.value, c.why);
}

// The job (fuzzyq/solve_job.hpp) of the plan and what the command line names: the table file,
// the starts, the checkpoints, the wisdom file, the memory limit and the progress line.
SolveJob job_of(const SolveArgs& args, const SolvePlan& plan, const SolverOptions& options,
                const CompileOptions& compile) {
  SolveJob job;
  job.plan = plan;
  job.plan.options = options;
  job.compile = compile;
  job.table_file = args.table;
  job.start.warm_start = args.warm_start;
  job.start.resume = args.resume;
  job.checkpoint = args.checkpoint;
  job.checkpoint_every = args.checkpoint_every;
  job.wisdom = args.wisdom;
  if (!args.max_memory.empty()) {
    job.max_memory = parse_bytes(args.max_memory, "--max-memory");
    job.max_memory_text = args.max_memory;
  }
  job.progress = solve_progress_logger();
  job.front = FrontEnd::command_line;
  return job;
}

#ifdef FUZZYQ_WITH_MPI
// Under mpirun: every rank solves its block of the states (fuzzyq::distributed), each starting
// and checkpointing only its own rows; rank 0 prints the table and writes the solution, as one
// artifact, and any rank's failure stops all of them with its message.
void run_solve_distributed(const SolveArgs& args, const ProblemDefinition& def,
                           const SolvePlan& plan, const std::string& problem_file) {
  const std::vector<Variant>& variants = plan.variants;
  const auto refuse = [](bool given, const char* flag) {
    if (given) {
      throw UsageError(fmt::format(
          "{} is not available under mpirun yet (docs/DISTRIBUTED.md): run without it", flag));
    }
  };
  refuse(!args.table.empty(), "--table");
  refuse(args.save_table, "--save-table");
  refuse(args.mat, "--mat");
  refuse(def.options.sweep_order == SweepOrder::cells, "--sweep-order cells");
  refuse(def.options.certificate == Certificate::span, "--certificate span");
  check_sweep_terms(def.problem.partition.size() * def.problem.actions.size(),
                    def.problem.partition.max_nonzeros(), def.problem.actions.size(), def.options);
  const int rank = MpiSession::rank(), ranks = MpiSession::ranks();
  if (rank != 0) spdlog::set_level(spdlog::level::warn);  // one log, rank 0's
  const Problem& problem = def.problem;
  const CompileOptions compile_opts = compile_options(args.problem, args.settings.threads);
  const distributed::StateBlock own =
      distributed::state_block(problem.partition.size(), ranks, rank);
  DistributedRun run;
  run.checkpoint = args.checkpoint;
  run.checkpoint_every = args.checkpoint_every;
  run.progress = solve_progress_logger();
  // Where each variant starts: a warm start's theta_0 on this rank's own states (a coarse grid is
  // solved whole on every rank, a block variant's with as many blocks as the fine one: it is
  // small, and the same everywhere whatever the ranks' cores), or a checkpoint's state.
  if (!args.wisdom.empty()) {
    try {
      read_plan_wisdom(args.wisdom);
    } catch (const std::exception&) {
      rethrow_in("--wisdom");
    }
  }
  std::vector<Variant> run_as;
  std::vector<int> blocks;
  for (Variant v : variants) {
    run_as.push_back(distributed::variant_on(v, ranks));
    blocks.push_back(is_block(run_as.back()) ? ranks : 1);
  }
  const SolveJob job = job_of(args, plan, def.options, compile_opts);
  std::vector<std::optional<WarmStartRecord>> warm;
  on_every_rank([&] {
    JobStarts starts = job_starts(problem, job.plan, job.start, job.compile, job.stop, job.front,
                                  run_as, ranks, own.begin, own.size());
    run.starts = std::move(starts.starts);
    warm = std::move(starts.records);
  });
  if (!args.resume.empty()) {
    std::vector<CheckpointEntry> entries;
    try {
      entries = read_distributed_checkpoint(args.resume, problem, def.options);
    } catch (const std::exception&) {
      rethrow_in("--resume");
    }
    run.starts = checkpoint_starts(
        entries, run_as, blocks, fmt::format("--resume '{}'", args.resume.string()), "mpirun -np");
  }
  spdlog::info("solving {} on {} ranks", problem.name, ranks);
  const DistributedSolve solved = solve_distributed(
      problem, variants, def.options,
      {compile_opts.layout, args.settings.threads, compile_opts.strict_bounds}, run);
  end_progress_line();
  nlohmann::json extra;
  if (rank == 0) {
    double compile_s = 0.0;
    for (const auto& [name, record] : solved.record.items()) {
      for (const auto& r : record.at("ranks"))
        compile_s = std::max(compile_s, r.at("seconds").at("compile").get<double>());
    }
    print_table(solved.results, warm, compile_s);
    extra = {
        {"threads_requested", args.settings.threads},
        {"distributed",
         {{"ranks", ranks},
          {"layout", std::string(to_string(compile_opts.layout.value_or(auto_layout(problem))))},
          {"variants", solved.record}}},
        {"peak_rss_bytes", peak_rss_bytes()},
        {"solve_plan", nlohmann::json::parse(to_json_text(plan))}};
    for (std::size_t k = 0; k < variants.size(); ++k) {
      if (warm[k]) {
        extra["warm_start"][std::string(to_string(solved.results[k].variant))] =
            nlohmann::json::parse(to_json_text(*warm[k]));
      }
    }
  }
  save_distributed(args.out, problem, solved, problem_file, extra.dump());
  spdlog::info("wrote {}", (args.out / "results.json").string());
}
#endif

void run_solve(const SolveArgs& given) {
  if (!given.checkpoint.empty()) {
    const auto same_place = [](const std::filesystem::path& p) {
      std::filesystem::path c = std::filesystem::weakly_canonical(std::filesystem::absolute(p));
      return c.has_filename() ? c : c.parent_path();  // "out/" is "out"
    };
    if (same_place(given.checkpoint) == same_place(given.out)) {
      throw UsageError(fmt::format(
          "--checkpoint '{}' and --out '{}' are one directory: the solution would replace the "
          "checkpoint it resumes from; give two",
          given.checkpoint.string(), given.out.string()));
    }
  }
  check_output_dir(given.out, "--out", "results.json");  // before minutes of work, not after
  if (!given.checkpoint.empty()) {
    check_output_dir(given.checkpoint, "--checkpoint", "checkpoint.json");
    if (!(given.checkpoint_every > 0.0) || !std::isfinite(given.checkpoint_every)) {
      throw UsageError(
          fmt::format("--checkpoint-every {} must be a positive number", given.checkpoint_every));
    }
  }
  ProblemDefinition def = resolve_problem(given.problem.choice);
  const std::vector<Variant> named = named_variants(given.variant, def);
  SolveArgs args = given;
  // The options before the plan: the problem's with the command line's on top (its threads as
  // given, for the plan does not depend on them).
  const SolveSettings settings = settings_of(args, def, named);
  const SolverOptions asked = solver_options(def.options, settings);
  const SolvePlan plan = plan_of(def.problem, asked, settings);
  const std::vector<Variant>& variants = plan.variants;
  args.settings.threads = usable_threads(given.settings.threads,
                                         std::any_of(variants.begin(), variants.end(), is_block));
  const ThreadCap thread_cap(args.settings.threads);
  SolverOptions options = plan.options;
  options.threads = args.settings.threads;
  if (options.certificate == Certificate::span) {
    for (Variant v : variants) {
      if (v != Variant::parallel) {
        throw UsageError(fmt::format(
            "--certificate span holds for the parallel variant only (the paper's Jacobi rule "
            "commutes with adding a constant), and --variant asks for {}: use --variant parallel "
            "or --certificate contraction",
            to_string(v)));
      }
    }
  }
  log_plan(plan);
  // What rebuilds this problem later, from results.json alone (empty for a model no file can
  // describe): the problem's settings and what was named, so that solving it again plans the same
  // route.
  def.options = asked;
  def.variants = named;
  std::string problem_file;
  try {
    problem_file = to_problem_file(def);
  } catch (const std::invalid_argument& e) {
    spdlog::warn("{}; the solution will not record a problem file", e.what());
  }
  def.options = options;
  def.variants = variants;
  const Problem& problem = def.problem;

#ifdef FUZZYQ_WITH_MPI
  if (MpiSession::active()) {
    run_solve_distributed(args, def, plan, problem_file);
    return;
  }
#endif
  // Ctrl-C or SIGTERM stops the compile, or the solve after its sweep with a last checkpoint.
  const SignalStop signals;
  SolveJob job = job_of(args, plan, options, compile_options(args.problem, args.settings.threads));
  job.stop = [] { return SignalStop::received() != 0; };
  job.compile.stop_requested = job.stop;
  const SolveJobResult solved = [&] {
    try {
      return run_solve_job(problem, job);
    } catch (const Cancelled&) {
      throw_interrupted(SignalStop::received(), "in the compile, before any sweep", {});
    }
  }();
  end_progress_line();
  if (solved.stopped)
    throw_interrupted(SignalStop::received(), solved.where_stopped, args.checkpoint);
  const std::vector<SolveResult>& results = solved.results;
  const CompiledModel& table = *solved.table;
  const double compile_s = solved.compile_seconds;
  for (const SolveResult& r : results) {
    if (!r.converged() && def.options.bound > 0.0) {
      spdlog::warn(
          "{} stopped after {} iterations ({}) with its certified error {} above --bound {}",
          to_string(r.variant), r.iterations, to_string(r.stop_reason), r.error_bound(),
          def.options.bound);
    } else if (!r.converged()) {
      spdlog::warn("{} stopped after {} iterations ({}) with delta {} > {}", to_string(r.variant),
                   r.iterations, to_string(r.stop_reason), r.final_delta(), def.options.delta);
    }
  }
  print_table(results, solved.warm_starts, compile_s);
  spdlog::info("compiled model {:.1f} MiB ({}), peak memory {:.1f} MiB", table.bytes() / 1048576.0,
               to_string(table.layout()), peak_rss_bytes() / 1048576.0);

  // Everything is computed; only now touch the output directory.
  nlohmann::json extra = {
      {"threads_requested", given.settings.threads},
      {"compile",
       {{"seconds", compile_s},
        {"rows", table.rows()},
        {"rows_per_second", static_cast<double>(table.rows()) / std::max(compile_s, 1e-9)},
        {"bytes", table.bytes()},
        {"bytes_per_row", static_cast<double>(table.bytes()) / static_cast<double>(table.rows())},
        {"layout", std::string(to_string(table.layout()))},
        // A stochastic model's disturbance nodes a row (its sub-rows each a row's bytes); 1 else.
        {"samples", table.samples()},
        {"loaded_from",
         args.table.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.table.string())}}}};
  if (args.save_table) extra["table_dir"] = "table";
  for (std::size_t k = 0; k < results.size(); ++k) {
    if (const auto& w = solved.warm_starts[k]) {
      extra["warm_start"][std::string(to_string(results[k].variant))] =
          nlohmann::json::parse(to_json_text(*w));
    }
  }
  extra["peak_rss_bytes"] = peak_rss_bytes();
  extra["solve_plan"] = nlohmann::json::parse(to_json_text(plan));
  // One artifact: the table (when asked) and the solution replace the old directory together.
  save_solution(args.out, problem, results, problem_file, extra.dump(),
                [&](const std::filesystem::path& dir) {
                  if (args.save_table) {
                    write_table_files(dir / "table", problem, table,
                                      nlohmann::json{{"seconds", compile_s}}.dump());
                  }
                  if (args.mat) write_solution_mat(dir / "solution.mat", problem, results);
                });
  spdlog::info("wrote {}", (args.out / "results.json").string());
}

}  // namespace

void add_solve_command(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand("solve", "Compile a problem and run fuzzy Q-iteration");
  add_problem_options(*cmd, args->problem);
  // Each flag and its help from the one table of solve options (fuzzyq/solve_option_table.hpp),
  // which Python's keywords read too.
  const auto option = [&](std::string_view keyword, auto& value) {
    const SolveOptionSpec& o = solve_option(keyword);
    return cmd->add_option(std::string(o.flag), value, option_help(o));
  };
  const auto flag = [&](std::string_view keyword, bool& value) {
    const SolveOptionSpec& o = solve_option(keyword);
    return cmd->add_flag(std::string(o.flag), value, option_help(o));
  };
  option("variant", args->variant);
  option("gamma", args->settings.gamma);
  option("delta", args->settings.delta);
  option("max_iter", args->settings.max_iter);
  option("bound", args->settings.bound);
  std::vector<std::string> certificates;
  for (const auto& c : kCertificates) certificates.emplace_back(c.name);
  option("certificate", args->settings.certificate)->check(CLI::IsMember(certificates));
  option("threads", args->settings.threads)->capture_default_str();
  option("serial_order", args->settings.serial_order);
  option("sweep_order", args->settings.sweep_order)->capture_default_str();
  option("plan", args->plan)->capture_default_str();
  option("wisdom", args->wisdom);
  option("max_memory", args->max_memory);
  option("max_sweep_terms", args->settings.max_sweep_terms);
  option("checkpoint", args->checkpoint);
  option("checkpoint_every", args->checkpoint_every)->capture_default_str();
  option("resume", args->resume)->check(non_empty("--resume"));
  option("warm_grid", args->warm_grid)->check(non_empty("--warm-grid"));
  option("warm_variant", args->settings.warm_variant)->check(non_empty("--warm-variant"));
  option("warm_start", args->warm_start);
  flag("mat", args->mat);
  flag("save_table", args->save_table);
  option("table", args->table);
  option("out", args->out)->capture_default_str();
  cmd->callback([args] { run_solve(*args); });
}

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
// fuzzyq.solve and fuzzyq.solve_all: every option of the command line by name, the compile and
// the sweeps without the GIL, a progress callback per sweep, and Ctrl-C stopping the solve after
// its sweep with KeyboardInterrupt.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <spdlog/logger.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <future>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "fuzzyq/checkpoint_files.hpp"
#include "fuzzyq/checkpoint_recorder.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/log.hpp"
#include "fuzzyq/memory.hpp"
#include "fuzzyq/plan_wisdom_file.hpp"
#include "fuzzyq/solution_files.hpp"
#include "fuzzyq/solve_job.hpp"
#include "fuzzyq/solve_option_table.hpp"
#include "fuzzyq/solve_plan.hpp"
#include "fuzzyq/solve_settings.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/thread_count.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/warm_start.hpp"
#include "interruption.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace fuzzyq::python {

std::optional<std::size_t> memory_limit(const py::object& value) {
  if (value.is_none()) return std::nullopt;
  if (py::isinstance<py::int_>(value)) {
    const auto bytes = py::cast<long long>(value);
    if (bytes < 1) {
      throw std::invalid_argument(
          fmt::format("max_memory = {}: a size is at least one byte", bytes));
    }
    return static_cast<std::size_t>(bytes);
  }
  if (!py::isinstance<py::str>(value)) {
    throw py::type_error(
        fmt::format("max_memory = {}: an int (bytes) or a str such as '8G' expected, not {}",
                    py::repr(value).cast<std::string>(),
                    py::type::handle_of(value).attr("__name__").cast<std::string>()));
  }
  try {
    return parse_memory_size(py::cast<std::string>(value));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("max_memory = ") + e.what());
  }
}

namespace {

// The keyword options of solve and solve_all: the command line's, by its names.
struct SolveArgs {
  // The options both front ends name alike (fuzzyq/solve_settings.hpp), set by their keywords; the
  // variants, the start and a replayed plan are the call's.
  SolveSettings settings;
  std::optional<std::string> layout;
  std::optional<std::string> replay;  // plan= a recorded solve plan, as JSON text
  std::optional<py::function> progress;
  std::optional<py::object> theta0;  // solve's only: any array-like
  std::optional<std::filesystem::path> checkpoint, resume, wisdom, warm_start;
  double checkpoint_every = 60.0;
  std::optional<std::size_t> max_memory;  // bytes; unset: the memory available
  std::string max_memory_text;            // as given, for the refusal
  bool strict_bounds = false;
};

// "'auto', 'estimate', 'measure'": the plan modes as Python writes them (kPlanModes).
std::string plan_modes_quoted() {
  std::string out;
  for (const auto& m : kPlanModes) out += (out.empty() ? "'" : ", '") + std::string(m.name) + "'";
  return out;
}

// What type each keyword takes, for the TypeError of a value of another type.
std::string expected_type(const std::string& name) {
  for (const char* number : {"gamma", "delta", "bound", "checkpoint_every", "max_sweep_terms"})
    if (name == number) return "a number";
  if (name == "max_iter" || name == "threads") return "an int";
  if (name == "strict_bounds") return "a bool";
  if (name == "checkpoint" || name == "resume" || name == "wisdom" || name == "warm_start")
    return "a path (str or os.PathLike)";
  if (name == "warm_grid") return "a list of ints";
  if (name == "progress") return "a callable";
  if (name == "max_memory") return "an int (bytes) or a str such as '8G'";
  if (name == "plan") return plan_modes_quoted() + ", a solve_plan dict or a directory";
  return "a str";
}

// One keyword's value into `a`; py::cast_error for a value of another type.
void set_option(SolveArgs& a, const std::string& name, const py::handle& value) {
  if (name == "gamma") a.settings.gamma = py::cast<double>(value);
  if (name == "delta") a.settings.delta = py::cast<double>(value);
  if (name == "bound") a.settings.bound = py::cast<double>(value);
  if (name == "max_iter") a.settings.max_iter = py::cast<int>(value);
  if (name == "threads") a.settings.threads = py::cast<int>(value);
  if (name == "serial_order") a.settings.serial_order = py::cast<std::string>(value);
  if (name == "layout") a.layout = py::cast<std::string>(value);
  if (name == "sweep_order") a.settings.sweep_order = py::cast<std::string>(value);
  if (name == "plan") {
    // A sweep planner's mode, or a recorded solve plan to replay: Result.solve_plan's dict, or
    // a solution directory whose results.json records one.
    if (py::isinstance<py::dict>(value)) {
      a.replay = py::cast<std::string>(py::module_::import("json").attr("dumps")(value));
    } else if (py::isinstance<py::str>(value) &&
               value_named(kPlanModes, value.cast<std::string>())) {
      a.settings.plan = py::cast<std::string>(value);
    } else {
      const auto dir = py::cast<std::filesystem::path>(value);
      std::error_code ec;
      if (!std::filesystem::exists(dir, ec)) {
        throw std::invalid_argument("plan = '" + dir.string() + "' is neither a mode (" +
                                    plan_modes_quoted() + ") nor a solution directory to replay");
      }
      a.replay = recorded_solve_plan(dir.filename() == "results.json" ? dir.parent_path() : dir);
      if (a.replay->empty()) {
        throw InputError("plan = '" + dir.string() +
                         "': its results.json records no solve_plan (an older solution)");
      }
    }
  }
  if (name == "certificate") a.settings.certificate = py::cast<std::string>(value);
  if (name == "progress") a.progress = py::cast<py::function>(value);
  if (name == "theta0") a.theta0 = py::reinterpret_borrow<py::object>(value);
  if (name == "checkpoint") a.checkpoint = py::cast<std::filesystem::path>(value);
  if (name == "resume") a.resume = py::cast<std::filesystem::path>(value);
  if (name == "wisdom") a.wisdom = py::cast<std::filesystem::path>(value);
  if (name == "warm_start") a.warm_start = py::cast<std::filesystem::path>(value);
  if (name == "checkpoint_every") a.checkpoint_every = py::cast<double>(value);
  if (name == "warm_grid") a.settings.warm_grid = py::cast<std::vector<std::size_t>>(value);
  if (name == "warm_variant") a.settings.warm_variant = py::cast<std::string>(value);
  if (name == "max_sweep_terms") a.settings.max_sweep_terms = py::cast<double>(value);
  if (name == "max_memory") {
    a.max_memory_text = py::cast<std::string>(py::str(value));
    a.max_memory = memory_limit(py::reinterpret_borrow<py::object>(value));
  }
  if (name == "strict_bounds") a.strict_bounds = py::cast<bool>(value);
}

// The options from keyword arguments; an unknown one is a ValueError naming it and the known, a
// value of another type a TypeError naming it and the type expected.
SolveArgs args_of(const py::kwargs& kwargs, bool with_theta0) {
  SolveArgs a;
  // The keywords: the table of solve options' (fuzzyq/solve_option_table.hpp), the command line's
  // flags by the same names.
  std::vector<std::string> known;
  for (const SolveOptionSpec& o : kSolveOptions) {
    if (o.python.empty() && (with_theta0 || o.keyword != "theta0")) known.emplace_back(o.keyword);
  }
  for (const auto& [key, value] : kwargs) {
    const auto name = py::cast<std::string>(key);
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument("unknown option '" + name + "' (known: " + list + ")");
    }
    if (value.is_none()) continue;  // the problem's own setting
    const auto refused = [&] {
      // pybind11's own words ("Unable to cast Python instance to C++ type") name neither.
      return py::type_error(fmt::format(
          "{} = {}: {} expected, not {}", name, py::repr(value).cast<std::string>(),
          expected_type(name), py::type::handle_of(value).attr("__name__").cast<std::string>()));
    };
    try {
      set_option(a, name, value);
    } catch (const py::cast_error&) {
      throw refused();
    } catch (const py::type_error&) {  // a py::function cast's own
      throw refused();
    }
  }

  if (!a.settings.warm_grid.empty() && (a.theta0 || a.resume || a.warm_start)) {
    throw std::invalid_argument(fmt::format(
        "warm_grid = {} is a start: give at most one of warm_grid, theta0, warm_start and resume",
        fmt::join(a.settings.warm_grid, ",")));
  }
  if (!(a.checkpoint_every > 0.0) || !std::isfinite(a.checkpoint_every)) {
    throw std::invalid_argument(fmt::format(
        "checkpoint_every = {}: must be a positive number of seconds", a.checkpoint_every));
  }
  return a;
}

// What the keywords name (fuzzyq/solve_settings.hpp), with the variants named and the start given.
SolveSettings settings_of(const SolveArgs& a, const std::vector<Variant>& named,
                          SolveRequest::Start start) {
  SolveSettings s = a.settings;
  s.front = FrontEnd::python;
  s.variants = named;
  if (a.replay) {
    s.replay = *a.replay;
    s.replay_where = "plan";
  }
  s.start = start;
  return s;
}

// The problem's options with the keywords on top (fuzzyq.Problem.solver_options' view too).
SolverOptions options_of(const ProblemDefinition& d, const SolveArgs& a) {
  return solver_options(d.options, settings_of(a, {}, SolveRequest::Start::none));
}

std::shared_ptr<ResultHandle> handle(const ProblemHandle& problem, SolveResult r,
                                     double compile_s) {
  auto h = std::make_shared<ResultHandle>();
  h->problem = problem;
  h->result = std::move(r);
  h->compile_seconds = compile_s;
  return h;
}

// The compile's options: the threads, layout and bounds asked for, stopped by Ctrl-C.
CompileOptions compile_options_of(const SolveArgs& a, Interruption& interruption) {
  CompileOptions c;
  c.stop_requested = [&interruption] { return interruption.stop(); };
  c.threads = a.settings.threads;
  c.strict_bounds = a.strict_bounds;
  if (a.layout) c.layout = parse_layout(*a.layout);
  return c;
}

// theta_0 from Python: states x actions, any float array (copied).
std::vector<double> start_of(const std::optional<py::object>& theta0, const ProblemDefinition& d) {
  if (!theta0) return {};
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(*theta0);
  const std::size_t states = d.problem.partition.size(), m = d.problem.actions.size();
  if (!a || a.ndim() != 2 || static_cast<std::size_t>(a.shape(0)) != states ||
      static_cast<std::size_t>(a.shape(1)) != m) {
    throw std::invalid_argument("theta0 must be an array of shape (" + std::to_string(states) +
                                ", " + std::to_string(m) + "): states x actions");
  }
  return {a.data(), a.data() + a.size()};
}

// Compiles the problem (unless a table is given) and solves the plan's variants side by side
// (fuzzyq/solve_job.hpp, as the command line does) without the GIL: from theta0, warm_start's
// saved solution, the plan's coarser grid or the checkpoint a.resume names, writing checkpoints
// to a.checkpoint (a last one however the solve ends, Ctrl-C included, before KeyboardInterrupt
// is raised).
std::vector<std::shared_ptr<ResultHandle>> run_solves(const ProblemHandle& problem,
                                                      const std::shared_ptr<TableHandle>& compiled,
                                                      const std::vector<Variant>& named,
                                                      const SolveArgs& given,
                                                      std::vector<double> theta0) {
  SolveArgs a = given;
  if (compiled && a.layout && parse_layout(*a.layout) != compiled->table->layout()) {
    throw std::invalid_argument(fmt::format(
        "layout = '{}', but the table given was compiled in '{}': compile again to change it",
        *a.layout, to_string(compiled->table->layout())));
  }
  if (compiled && a.strict_bounds) {
    throw std::invalid_argument(
        "strict_bounds applies to a compile, and the table given is compiled: pass it to "
        "fuzzyq.compile");
  }
  // The plan from the threads as given (it does not depend on them); then the threads the solve
  // runs on, as the command line decides them (fuzzyq/thread_count.hpp), held for the call.
  SolveJob job;
  const SolveSettings settings =
      settings_of(a, named,
                  a.resume                          ? SolveRequest::Start::checkpoint
                  : !theta0.empty() || a.warm_start ? SolveRequest::Start::theta
                                                    : SolveRequest::Start::none);
  job.plan = plan_of(problem->problem, solver_options(problem->options, settings), settings);
  const std::vector<Variant>& variants = job.plan.variants;
  a.settings.threads = usable_threads(
      a.settings.threads, std::any_of(variants.begin(), variants.end(), is_block), "threads =");
  const ThreadCap thread_cap(a.settings.threads);
  job.plan.options.threads = a.settings.threads;
  logger()->info(
      "plan: {} ({})", job.plan.route,
      job.plan.decided_by == "goal" ? "chosen for the bound: no variant named" : "as named");
  Interruption interruption;
  CompileWarnings warnings;
  job.compile = compile_options_of(a, interruption);
  job.compile.on_warning = warnings.sink();
  if (compiled) job.table = compiled->table;
  job.start.theta0 = std::move(theta0);
  job.start.warm_start = a.warm_start.value_or(std::filesystem::path());
  job.start.resume = a.resume.value_or(std::filesystem::path());
  job.checkpoint = a.checkpoint.value_or(std::filesystem::path());
  job.checkpoint_every = a.checkpoint_every;
  job.wisdom = a.wisdom.value_or(std::filesystem::path());
  job.max_memory = a.max_memory;
  job.max_memory_text = a.max_memory_text;
  job.progress = interruption.observer(a.progress);
  job.stop = [&interruption] { return interruption.stop(); };
  job.front = FrontEnd::python;
  std::optional<SolveJobResult> solved =
      run_interruptibly(interruption, [&]() -> std::optional<SolveJobResult> {
        try {
          SolveJobResult r = run_solve_job(problem->problem, job);
          // Said here: a KeyboardInterrupt is raised as soon as this returns.
          if (r.stopped && a.checkpoint) {
            logger()->warn("stopped ({}); checkpoint written to '{}': resume='{}' continues",
                           r.where_stopped, a.checkpoint->string(), a.checkpoint->string());
          }
          return r;
        } catch (const Cancelled&) {
          if (!interruption.stop()) throw;
          return std::nullopt;  // Ctrl-C in a compile: its KeyboardInterrupt is raised
        }
      });
  warnings.raise();
  const double compile_s = compiled ? compiled->compile_seconds : solved->compile_seconds;
  const std::string plan_json = to_json_text(job.plan);
  std::vector<std::shared_ptr<ResultHandle>> out;
  for (std::size_t k = 0; k < solved->results.size(); ++k) {
    out.push_back(handle(problem, std::move(solved->results[k]), compile_s));
    out.back()->warm_start = std::move(solved->warm_starts[k]);
    out.back()->solve_plan = plan_json;
  }
  return out;
}

// The first argument of solve and solve_all: a Problem, or a Table (compiled already) and its
// problem; a TypeError naming both otherwise.
std::pair<ProblemHandle, std::shared_ptr<TableHandle>> problem_or_table(const py::object& what) {
  if (py::isinstance<TableHandle>(what)) {
    auto t = what.cast<std::shared_ptr<TableHandle>>();
    return {t->problem, t};
  }
  if (py::isinstance<ProblemDefinition>(what)) return {what.cast<ProblemHandle>(), nullptr};
  throw py::type_error(
      fmt::format("problem = {}: a fuzzyq.Problem or a fuzzyq.Table expected, not {}",
                  py::repr(what).cast<std::string>(),
                  py::type::handle_of(what).attr("__name__").cast<std::string>()));
}

// The options part of solve's and solve_all's docstrings: each keyword with the help text the
// command line's --help shows for its flag (fuzzyq/solve_option_table.hpp).
std::string options_doc() {
  std::string out =
      "Options (None: the problem's own setting; the command line's flags by the same "
      "names):";
  for (const SolveOptionSpec& o : kSolveOptions) {
    if (!o.python.empty()) continue;
    out += fmt::format("\n  {}{}: {}", o.keyword,
                       o.flag.empty() ? "" : fmt::format(" ({})", o.flag), option_help(o));
  }
  out += "\nCtrl-C stops the solve after its sweep and raises KeyboardInterrupt.";
  return out;
}

}  // namespace

void bind_solve(py::module_& m) {
  m.def(
      "solve_options",
      [] {
        py::list out;
        for (const SolveOptionSpec& o : kSolveOptions) {
          out.append(py::dict("keyword"_a = std::string(o.keyword), "flag"_a = std::string(o.flag),
                              "help"_a = option_help(o), "python"_a = std::string(o.python),
                              "cli"_a = std::string(o.cli)));
        }
        return out;
      },
      "The options of a solve, from the one table the command line's flags and these keywords are "
      "made from: a list of dicts (keyword, flag, help; python: what Python does instead when it "
      "has no such keyword, cli: what the command line does instead when it has no such flag).");
  m.def(
      "solve",
      [](const py::object& what, const std::optional<std::string>& variant,
         const py::kwargs& kwargs) {
        const auto [problem, compiled] = problem_or_table(what);
        const SolveArgs a = args_of(kwargs, true);
        if (a.theta0 && a.resume) throw std::invalid_argument("give theta0 or resume, not both");
        std::vector<double> theta0 = start_of(a.theta0, *problem);
        // No variant named: with a bound the plan's route to it (one variant), else parallel.
        std::vector<Variant> named;
        if (variant) {
          named = {parse_variant(*variant)};
        } else if (!a.replay && !(options_of(*problem, a).bound > 0.0)) {
          named = {Variant::parallel};
        }
        return run_solves(problem, compiled, named, a, std::move(theta0)).front();
      },
      "problem"_a, "variant"_a = py::none(),
      (std::string("solve(problem, variant=None, **options): compiles the problem (or takes "
                   "the fuzzyq.Table given in its place: no model calls) and solves one variant "
                   "(") +
       variant_names() +
       std::string("); None: with a bound, the solve plan's fastest "
                   "route to it (Result.solve_plan says which and why), else 'parallel'; theta0 "
                   "(states x actions) starts it from a given theta (default zero).\n") +
       options_doc())
          .c_str());
  m.def(
      "solve_all",
      [](const py::object& what, const std::optional<std::string>& variants,
         const py::kwargs& kwargs) {
        const auto [problem, compiled] = problem_or_table(what);
        const SolveArgs a = args_of(kwargs, false);
        // None: the recorded plan's when plan= replays one, else the paper's two.
        std::vector<Variant> named;
        if (variants || !a.replay) named = parse_variants(variants.value_or("both"));
        return run_solves(problem, compiled, named, a, {});
      },
      "problem"_a, "variants"_a = py::none(),
      (std::string("solve_all(problem, variants=None, **options): compiles the problem once "
                   "(or takes the fuzzyq.Table given in its place) and solves several variants "
                   "side by side where the threads allow ('both', "
                   "which None means unless plan= replays a recorded route: the paper's parallel "
                   "and serial; 'all'; or a comma-separated list); the "
                   "progress callback may be called from several threads.\n") +
       options_doc())
          .c_str());
}

}  // namespace fuzzyq::python

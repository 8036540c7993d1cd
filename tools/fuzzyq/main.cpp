// SPDX-License-Identifier: MIT
// fuzzyq: the command line over libfuzzyq. Subcommands are added by their own files; this one only
// parses, sets up logging and turns exceptions into one clear line and an exit status
// (cli_parse.hpp: 2 bad usage, 3 invalid input, 4 numerical failure, 5 I/O, 1 anything else).
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <exception>

#include "checkpointer.hpp"
#include "cli_parse.hpp"
#include "compile_command.hpp"
#include "evaluate_command.hpp"
#include "fuzzyq/sweep_plan.hpp"
#include "fuzzyq/version.hpp"
#include "logging.hpp"
#include "plot_command.hpp"
#include "problems_command.hpp"
#include "simulate_command.hpp"
#include "solve_command.hpp"
#include "study_command.hpp"
#include "verify_command.hpp"
#ifdef FUZZYQ_WITH_MPI
#include "solve_distributed.hpp"
#endif

int main(int argc, char** argv) {
#ifdef FUZZYQ_WITH_MPI
  // Under mpirun every rank runs this same command line; errors are printed by rank 0 only (each
  // rank's reaches it through on_every_rank), and every rank exits with the same status.
  const fuzzyq::cli::MpiSession mpi(argc, argv);
  const bool speaks = fuzzyq::cli::MpiSession::rank() == 0;
#else
  const bool speaks = true;
#endif
  fuzzyq::cli::set_command_line(argc, argv);
  CLI::App app{"fuzzyq: fuzzy Q-iteration for continuous-state control (libfuzzyq)"};
  app.set_version_flag("--version", fuzzyq::version());
  bool verbose = false;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbose, "Log debug detail");
  app.add_flag("-q,--quiet", quiet, "Log warnings and errors only");
  app.require_subcommand(1);
  // -v and -q also after the subcommand: `fuzzyq solve -q` is how people type it.
  app.fallthrough();
  // FUZZYQ_PARSE_ONLY=1: check a command line and stop before it runs (tests/docs check every
  // command the docs show this way).
  const bool parse_only = std::getenv("FUZZYQ_PARSE_ONLY") != nullptr;
  app.parse_complete_callback([&] {
    if (parse_only) throw CLI::Success();
    fuzzyq::cli::configure_logging(verbose, quiet);
    // A bad FUZZYQ_CPU stops the command here, before any work, not at its first sweep.
    spdlog::debug("kernels: the {} copy", fuzzyq::kernels_cpu_target());
  });
  fuzzyq::cli::add_solve_command(app);
  fuzzyq::cli::add_compile_command(app);
  fuzzyq::cli::add_evaluate_command(app);
  fuzzyq::cli::add_plot_command(app);
  fuzzyq::cli::add_simulate_command(app);
  fuzzyq::cli::add_problems_command(app);
  fuzzyq::cli::add_study_command(app);
  fuzzyq::cli::add_verify_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message (or the help) and has its own codes; ours are 0 and 2.
    return app.exit(e) == 0 ? fuzzyq::cli::kExitOk : fuzzyq::cli::kExitUsage;
  } catch (const std::exception& e) {
    if (speaks) fmt::print(stderr, "fuzzyq: error: {}\n", e.what());
    return fuzzyq::cli::exit_status(e);
  }
  return 0;
}

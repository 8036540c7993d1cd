// SPDX-License-Identifier: MIT
#pragma once

#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq::cli {

// Logs go to stderr through spdlog, so stdout holds only results. --quiet keeps warnings and
// errors, --verbose adds debug lines.
void configure_logging(bool verbose, bool quiet);

// Progress reporters for long work: a log line at most every couple of seconds.
[[nodiscard]] std::function<void(const CompileProgress&)> compile_progress_logger();
// Thread-safe: variants solved side by side report to one logger.
[[nodiscard]] IterationObserver solve_progress_logger();
// Ends the live progress line of a terminal (after the solves that reported to it).
void end_progress_line();

}  // namespace fuzzyq::cli

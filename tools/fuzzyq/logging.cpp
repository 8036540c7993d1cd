// SPDX-License-Identifier: MIT
#include "logging.hpp"

#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "fuzzyq/log.hpp"

namespace fuzzyq::cli {

void configure_logging(bool verbose, bool quiet) {
  auto logger = spdlog::stderr_color_mt("fuzzyq");
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  spdlog::set_default_logger(logger);
  fuzzyq::set_logger(logger);  // the library's lines in the same log, at the same level
  spdlog::set_level(quiet     ? spdlog::level::warn
                    : verbose ? spdlog::level::debug
                              : spdlog::level::info);
}

std::function<void(const CompileProgress&)> compile_progress_logger() {
  // As for the solve below: one line rewritten in place on a terminal, else a line every report
  // (about twice a second) once the compile has run for 2 s.
  const bool live = isatty(STDERR_FILENO) && spdlog::get_level() <= spdlog::level::info;
  return [live](const CompileProgress& p) {
    const double rate = static_cast<double>(p.rows_done) / std::max(p.seconds, 1e-9);
    const bool done = p.rows_done == p.rows_total;
    if (live) {
      fmt::print(stderr, "\rcompile: {} / {} rows ({:.0f} rows/s){}", p.rows_done, p.rows_total,
                 rate, done ? "\n" : "");
      std::fflush(stderr);
      return;
    }
    if (done && p.seconds < 2.0) return;  // short compiles log once, at the end (compile_model)
    spdlog::info("compile: {} / {} rows ({:.0f} rows/s)", p.rows_done, p.rows_total, rate);
  };
}

IterationObserver solve_progress_logger() {
  // Variants may run side by side (solve_all), so reports come from several threads: one state
  // under a mutex, with each variant's latest report. On a terminal one line shows them all,
  // rewritten in place 5 times a second; otherwise (a log file, CI) a log line per variant every 2
  // seconds. Quiet runs show neither.
  struct State {
    std::mutex mutex;
    std::map<Variant, std::string> status;
    std::map<Variant, double> last_logged;
    double last_drawn = -1.0;
  };
  auto state = std::make_shared<State>();
  const bool live = isatty(STDERR_FILENO) && spdlog::get_level() <= spdlog::level::info;
  return [state, live](const IterationReport& r) {
    // The contraction gives delta_tau ~ delta_1 * gamma^tau, so reaching the target takes about
    // log(target / delta) / log(gamma) more sweeps.
    const double remaining = r.delta > r.target_delta && r.gamma > 0.0
                                 ? std::ceil(std::log(r.target_delta / r.delta) / std::log(r.gamma))
                                 : 0.0;
    spdlog::debug("{} iteration {}: delta {:.6g}", to_string(r.variant), r.iteration, r.delta);
    const bool done = r.delta <= r.target_delta || r.iteration >= r.max_iterations;
    const std::lock_guard lock(state->mutex);
    if (live) {
      state->status[r.variant] = fmt::format("{} {:>5} (delta {:.3g}, ~{:.0f} more)",
                                             to_string(r.variant), r.iteration, r.delta, remaining);
      if (done)
        state->status[r.variant] = fmt::format("{} done at {}", to_string(r.variant), r.iteration);
      if (r.seconds - state->last_drawn >= 0.2 || done) {
        state->last_drawn = r.seconds;
        std::string line;
        for (const auto& [v, text] : state->status) line += (line.empty() ? "" : " | ") + text;
        fmt::print(stderr, "\r{:<100}", line);
        std::fflush(stderr);
      }
      return ObserverAction::proceed;
    }
    double& last = state->last_logged[r.variant];
    if (r.seconds - last >= 2.0) {
      last = r.seconds;
      spdlog::info("{}: iteration {}, delta {:.6g}, about {:.0f} more to reach {}",
                   to_string(r.variant), r.iteration, r.delta, remaining, r.target_delta);
    }
    return ObserverAction::proceed;
  };
}

void end_progress_line() {
  if (isatty(STDERR_FILENO) && spdlog::get_level() <= spdlog::level::info) fmt::print(stderr, "\n");
}

}  // namespace fuzzyq::cli

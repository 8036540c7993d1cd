// SPDX-License-Identifier: MIT
#include "logging.hpp"

#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace fuzzyq::cli {

void configure_logging(bool verbose, bool quiet) {
  auto logger = spdlog::stderr_color_mt("fuzzyq");
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  spdlog::set_default_logger(logger);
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
  auto last = std::make_shared<double>(0.0);
  // On a terminal one line is rewritten in place, 5 times a second; otherwise (a log file, CI) a
  // log line every 2 seconds. Quiet runs show neither.
  const bool live = isatty(STDERR_FILENO) && spdlog::get_level() <= spdlog::level::info;
  return [last, live](const IterationReport& r) {
    // The contraction gives delta_tau ~ delta_1 * gamma^tau, so reaching the target takes about
    // log(target / delta) / log(gamma) more sweeps.
    const double remaining = r.delta > r.target_delta && r.gamma > 0.0
                                 ? std::ceil(std::log(r.target_delta / r.delta) / std::log(r.gamma))
                                 : 0.0;
    spdlog::debug("{} iteration {}: delta {:.6g}", to_string(r.variant), r.iteration, r.delta);
    const bool done = r.delta <= r.target_delta || r.iteration >= r.max_iterations;
    if (live) {
      if (r.seconds - *last >= 0.2 || done) {
        *last = r.seconds;
        fmt::print(
            stderr, "\r{}: iteration {:>5}, delta {:<12.6g} about {:>5.0f} more  {:>7.1f} s{}",
            to_string(r.variant), r.iteration, r.delta, remaining, r.seconds, done ? "\n" : "");
        std::fflush(stderr);
      }
      return ObserverAction::proceed;
    }
    if (r.seconds - *last >= 2.0) {
      *last = r.seconds;
      spdlog::info("{}: iteration {}, delta {:.6g}, about {:.0f} more to reach {}",
                   to_string(r.variant), r.iteration, r.delta, remaining, r.target_delta);
    }
    return ObserverAction::proceed;
  };
}

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#pragma once

// Checkpoints of a running solve, and its stop on SIGINT or SIGTERM (issue 11): the solve stops
// after the sweep in which the signal arrived, writes a last checkpoint and says how to resume;
// `--resume DIR` continues and ends bitwise where the uninterrupted solve would have.
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzzyq/checkpoint_files.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq::cli {

// A solve stopped by a signal: main() exits with 128 + the signal's number, as shells expect.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
  [[nodiscard]] int signal() const noexcept { return signal_; }

 private:
  int signal_;
};

// The error that ends a solve a signal stopped: `where` says how far each variant got, and the
// message how to resume from `checkpoint` (empty: none was asked for, so nothing was kept).
[[noreturn]] void throw_interrupted(int signal, const std::string& where,
                                    const std::filesystem::path& checkpoint);

// Catches SIGINT and SIGTERM while it lives (the previous handlers come back after); the first
// signal asks the solve to stop after its current sweep, a second one kills as usual.
class SignalStop {
 public:
  SignalStop();
  ~SignalStop();
  SignalStop(const SignalStop&) = delete;
  SignalStop& operator=(const SignalStop&) = delete;
  // The signal received, or 0.
  [[nodiscard]] static int received() noexcept;
};

class Checkpointer {
 public:
  // dir empty: no checkpoints, but a signal still stops the solve. `starts` are where the
  // variants begin (a resume's), `threads` what each runs on.
  Checkpointer(std::filesystem::path dir, double every_seconds, const Problem& problem,
               const SolverOptions& options, const std::vector<Variant>& variants,
               const std::vector<SolveStart>& starts, const std::vector<int>& threads);

  // `inner` (the progress line) wrapped: each variant's deltas recorded, a checkpoint written every
  // `every_seconds`, and every variant stopped after the sweep in which a signal arrived.
  [[nodiscard]] IterationObserver observe(IterationObserver inner);

  // After a solve that ended by itself: its final state written (if asked for), so that a capped
  // solve continues with a raised --max-iter and a finished one resumes at once.
  void finish();

  // After a solve that a signal stopped: the last checkpoint written (if asked for), and the
  // Interrupted error that says how to resume.
  [[noreturn]] void interrupted(int signal);

 private:
  struct Variant_ {
    int threads = 1;
    std::vector<double> deltas;  // every delta so far, a resume's included
    SolveStart snapshot;         // the last state kept for a checkpoint
  };
  void write_locked();

  std::filesystem::path dir_;
  double every_;
  const Problem& problem_;
  SolverOptions options_;
  std::vector<Variant> order_;
  std::map<Variant, Variant_> state_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_write_;
};

// The command line as given (for the resume hint), recorded by main().
void set_command_line(int argc, char** argv);
[[nodiscard]] const std::string& command_line();

}  // namespace fuzzyq::cli

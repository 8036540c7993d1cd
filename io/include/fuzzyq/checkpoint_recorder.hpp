// SPDX-License-Identifier: MIT
#pragma once

// Checkpoints of a running solve, as the command line's --checkpoint and Python's checkpoint=
// write them: every variant's deltas recorded, a checkpoint written every so many seconds, and a
// last one when the solve stops early (a signal, Ctrl-C, a callback), so that a resume ends
// bitwise where the uninterrupted solve would have.
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzyq/checkpoint_files.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq {

// The threads a variant runs on as solve_all runs it, which checkpoint.json records: a block
// variant's blocks (options.threads, or every core for 0), which its resume must keep; one for
// the others.
[[nodiscard]] int checkpoint_threads(Variant variant, const SolverOptions& options);

// Where each of `variants` continues from the entries of a checkpoint (read_checkpoint's):
// fuzzyq::InputError when one is missing or a block variant ran with other blocks than
// checkpoint_threads gives now. `origin` names the checkpoint in messages, `blocks_flag` what
// sets a block variant's blocks ("--threads", "mpirun -np", "threads=").
[[nodiscard]] std::vector<SolveStart> checkpoint_starts(const std::vector<CheckpointEntry>& entries,
                                                        const std::vector<Variant>& variants,
                                                        const std::vector<int>& threads,
                                                        std::string_view origin,
                                                        std::string_view blocks_flag);

class CheckpointRecorder {
 public:
  // dir empty: nothing is written, but the deltas are still counted (for where()). `starts` are
  // where the variants begin (a resume's), `threads` what each runs on (checkpoint_threads).
  // `stop_requested` says whether the solve is being stopped from outside (a signal): the sweep
  // it is seen in is the last, and its state is kept for the last checkpoint.
  CheckpointRecorder(std::filesystem::path dir, double every_seconds, const Problem& problem,
                     const SolverOptions& options, const std::vector<Variant>& variants,
                     const std::vector<SolveStart>& starts, const std::vector<int>& threads,
                     std::function<bool()> stop_requested);

  // `inner` (a progress line, a callback) wrapped: each sweep recorded, a checkpoint written when
  // one is due, every variant stopped after the sweep in which stop_requested() holds.
  [[nodiscard]] IterationObserver observe(IterationObserver inner);

  // After the solve, however it ended, with its results (one per variant, in their order): each
  // variant's last state written (if a directory was given), so that a capped solve continues
  // with a raised max_iter, a stopped one where it stopped (a sweep a stop request abandoned left
  // theta as the last whole sweep did), and a finished one resumes at once.
  void finish(const std::vector<SolveResult>& results);

  // How far each variant got: "parallel after sweep 12, serial after sweep 11".
  [[nodiscard]] std::string where();

  [[nodiscard]] const std::filesystem::path& dir() const noexcept { return dir_; }

 private:
  struct Progress {
    int threads = 1;
    std::vector<double> deltas;  // every delta so far, a resume's included
    SolveStart snapshot;         // the last state kept for a checkpoint (none without a dir)
  };
  void write_locked();

  std::filesystem::path dir_;
  double every_;
  const Problem& problem_;
  SolverOptions options_;
  std::vector<Variant> order_;
  std::map<Variant, Progress> state_;
  std::function<bool()> stop_requested_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_write_;
};

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq {

// A checkpoint of a solve in progress (docs/FORMATS.md): a directory with checkpoint.json (the
// problem's identity, as in a solution; the options; a hash of both; per variant the sweeps done,
// their deltas and its threads) and theta-<variant>.npy, replaced as a whole at each write
// (replace_directory), so that a kill at any instant leaves the previous checkpoint or the new one.
inline constexpr const char* kCheckpointFormat = "fuzzyq-checkpoint";
inline constexpr int kCheckpointFormatVersion = 2;

struct CheckpointEntry {
  Variant variant = Variant::parallel;
  int threads = 1;   // what it ran on: a block variant's blocks, so it must resume on as many
  SolveStart start;  // theta after `start.iterations` sweeps, and their deltas
};

// The hash of a problem and the options that decide its iterates (gamma, delta, bound, the serial
// and sweep orders; not max_iter or threads): FNV-1a over their canonical JSON text.
[[nodiscard]] std::uint64_t checkpoint_hash(const Problem& problem, const SolverOptions& options);

void write_checkpoint(const std::filesystem::path& dir, const Problem& problem,
                      const SolverOptions& options, const std::vector<CheckpointEntry>& entries);

// Reads a checkpoint for `problem` solved with `options`. fuzzyq::InputError naming what differs
// when it is of another problem (its identity, as for solutions) or other options (gamma, delta,
// bound, serial_order, sweep_order: max_iter may be raised to continue a capped solve), or damaged;
// fuzzyq::IoError when it cannot be read.
[[nodiscard]] std::vector<CheckpointEntry> read_checkpoint(const std::filesystem::path& dir,
                                                           const Problem& problem,
                                                           const SolverOptions& options);

}  // namespace fuzzyq

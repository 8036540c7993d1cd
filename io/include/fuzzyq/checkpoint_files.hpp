// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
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

// What checkpoint.json records of one variant, for writers and readers that handle the theta
// files themselves (a distributed solve: each rank its own rows).
struct CheckpointRecord {
  Variant variant = Variant::parallel;
  int threads = 1;
  int iterations = 0;
  std::vector<double> deltas;
  std::string theta_file;   // inside the checkpoint; empty for theta_0 = 0 before any sweep
  std::string theta_fnv1a;  // of the file's data (fuzzyq/theta_checksum.hpp)
  std::optional<SpanRecord> span = std::nullopt;  // a finished span solve's (SolveStart::span)
  // A SerialOrder::value solve's visit order (SolveStart::value_order), an int32 array inside the
  // checkpoint, and the FNV-1a of its bytes; both empty for the other orders.
  std::string order_file = {};
  std::string order_fnv1a = {};
};

void write_checkpoint(const std::filesystem::path& dir, const Problem& problem,
                      const SolverOptions& options, const std::vector<CheckpointEntry>& entries);

// checkpoint.json for `records` into `tmp`, a checkpoint directory being made (inside
// replace_directory) whose theta files are already there.
void write_checkpoint_record(const std::filesystem::path& tmp, const Problem& problem,
                             const SolverOptions& options,
                             const std::vector<CheckpointRecord>& records);

// Reads a checkpoint for `problem` solved with `options`. fuzzyq::InputError naming what differs
// when it is of another problem (its identity, as for solutions) or other options (gamma, delta,
// bound, serial_order, sweep_order: max_iter may be raised to continue a capped solve), or damaged;
// fuzzyq::IoError when it cannot be read.
[[nodiscard]] std::vector<CheckpointEntry> read_checkpoint(const std::filesystem::path& dir,
                                                           const Problem& problem,
                                                           const SolverOptions& options);
// read_checkpoint's checks of checkpoint.json alone; the theta files are the caller's to read
// and check against their records (a theta_file is a plain name inside the checkpoint, present
// when iterations > 0 and for a warm start's theta_0 before its first sweep).
[[nodiscard]] std::vector<CheckpointRecord> read_checkpoint_record(const std::filesystem::path& dir,
                                                                   const Problem& problem,
                                                                   const SolverOptions& options);

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
// Checkpoints of a distributed solve in the single-process format (fuzzyq/checkpoint_files.hpp):
// each rank writes and reads only its own rows of each theta file, and the checksum of a file is
// continued from rank to rank, so that no rank holds all of theta.
#include <fmt/format.h>
#include <mpi.h>

#include <cstdint>
#include <vector>

#include "collective_files.hpp"
#include "fuzzyq/checkpoint_files.hpp"
#include "fuzzyq/distributed.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/npy.hpp"
#include "fuzzyq/theta_checksum.hpp"

namespace fuzzyq::distributed {

void save_distributed_checkpoint(MPI_Comm comm, const std::filesystem::path& dir,
                                 const Problem& problem, const SolverOptions& options,
                                 const std::vector<CheckpointEntry>& entries) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const std::size_t states = problem.partition.size(), m = problem.actions.size();
  const StateBlock own = state_block(states, ranks, rank);
  // Which entries hold a theta (after a sweep, or a warm start's before it) must be the same on
  // every rank, and each rank's the size of its own rows: checked together before any file.
  std::vector<std::uint8_t> with_theta;
  on_every_rank(comm, [&] {
    for (const CheckpointEntry& e : entries) {
      const bool mine = !e.start.theta.empty();
      if (mine && e.start.theta.size() != own.size() * m) {
        throw std::invalid_argument(fmt::format(
            "save_distributed_checkpoint: {} holds {} theta entries, rank {}'s {} states x {} "
            "actions need {}",
            to_string(e.variant), e.start.theta.size(), rank, own.size(), m, own.size() * m));
      }
      if (e.start.iterations > 0 && !mine) {
        throw std::invalid_argument(
            fmt::format("save_distributed_checkpoint: {} after {} sweeps holds no theta on rank {}",
                        to_string(e.variant), e.start.iterations, rank));
      }
      with_theta.push_back(mine ? 1 : 0);
    }
  });
  std::vector<std::uint8_t> everywhere(with_theta.size()), anywhere(with_theta.size());
  const int count = static_cast<int>(with_theta.size());
  MPI_Allreduce(with_theta.data(), everywhere.data(), count, MPI_UINT8_T, MPI_MIN, comm);
  MPI_Allreduce(with_theta.data(), anywhere.data(), count, MPI_UINT8_T, MPI_MAX, comm);
  if (everywhere != anywhere) {
    throw std::invalid_argument(
        "save_distributed_checkpoint: a variant holds a theta on some ranks and none on others");
  }
  detail::replace_directory_together(
      comm, dir, "checkpoint.json", [&](const std::filesystem::path& tmp) {
        std::vector<CheckpointRecord> records;
        for (std::size_t k = 0; k < entries.size(); ++k) {
          const CheckpointEntry& e = entries[k];
          CheckpointRecord r{e.variant, e.threads, e.start.iterations, e.start.deltas, {}, {}};
          if (everywhere[k] != 0) {
            r.theta_file = fmt::format("theta-{}.npy", to_string(e.variant));
            detail::write_theta_rows(comm, (tmp / r.theta_file).string(), states, m, own,
                                     e.start.theta);
          }
          r.theta_fnv1a = theta_checksum_hex(detail::theta_checksum_of(comm, e.start.theta));
          records.push_back(std::move(r));
        }
        if (rank == 0) write_checkpoint_record(tmp, problem, options, records);
      });
}

std::vector<CheckpointEntry> read_distributed_checkpoint(MPI_Comm comm,
                                                         const std::filesystem::path& dir,
                                                         const Problem& problem,
                                                         const SolverOptions& options) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const std::size_t states = problem.partition.size(), m = problem.actions.size();
  const StateBlock own = state_block(states, ranks, rank);
  const std::string file = (dir / "checkpoint.json").string();
  std::vector<CheckpointRecord> records;
  on_every_rank(comm, [&] { records = read_checkpoint_record(dir, problem, options); });
  std::vector<CheckpointEntry> entries;
  for (CheckpointRecord& r : records) {
    CheckpointEntry e{r.variant, r.threads, {{}, r.iterations, std::move(r.deltas)}};
    if (!r.theta_file.empty()) {
      on_every_rank(comm, [&] {
        const std::filesystem::path theta = dir / r.theta_file;
        NpyMatrix rows;
        try {
          rows = read_npy_rows(theta, states, m, own.begin, own.size());
        } catch (const InputError& err) {
          throw InputError(fmt::format("checkpoint '{}': {}", file, err.what()));
        }
        require_finite(rows, theta);
        e.start.theta = std::move(rows.data);
      });
    }
    // Every rank's rows read: the checksum over all of them, in rank order.
    if (theta_checksum_hex(detail::theta_checksum_of(comm, e.start.theta)) != r.theta_fnv1a) {
      throw InputError(
          fmt::format("checkpoint '{}': {}: '{}' does not match its checksum theta_fnv1a: it was "
                      "edited, damaged or swapped with another variant's",
                      file, to_string(r.variant), r.theta_file));
    }
    entries.push_back(std::move(e));
  }
  return entries;
}

}  // namespace fuzzyq::distributed

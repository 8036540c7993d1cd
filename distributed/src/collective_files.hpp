// SPDX-License-Identifier: MIT
#pragma once

// The pieces of a directory that all ranks write together (a solution, a checkpoint): one
// artifact replaced atomically by rank 0, theta files with each rank's rows at their offsets
// (MPI-IO), and their checksum continued from rank to rank, so that no rank holds all of theta.
#include <mpi.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>

#include "fuzzyq/distributed.hpp"

namespace fuzzyq::distributed::detail {

// Every rank learns whether every rank succeeded.
[[nodiscard]] bool all_ok(MPI_Comm comm, bool ok);

// One states x actions theta file, written by every rank: rank 0 its .npy header, each rank its
// rows (own) at their offset. Collective; agreed after each step, so that every rank throws
// fuzzyq::IoError at the same point or none does.
void write_theta_rows(MPI_Comm comm, const std::string& path, std::size_t states,
                      std::size_t actions, StateBlock own, std::span<const double> own_theta);

// theta_checksum of the whole theta, the ranks' rows in rank order: each rank continues its
// predecessor's value over its own rows. Collective; the result on every rank.
[[nodiscard]] std::uint64_t theta_checksum_of(MPI_Comm comm, std::span<const double> own_theta);

// Replaces `dir` (a directory holding `marker`, or none) with a new one, as replace_directory
// does: rank 0 makes the temporary directory and shares its name, `write(tmp)` runs on every rank
// (its collective steps first; rank 0's own writes last), and rank 0 swaps it in. Collective; a
// failure on any rank is every rank's (on_every_rank).
void replace_directory_together(MPI_Comm comm, const std::filesystem::path& dir,
                                const std::string& marker,
                                const std::function<void(const std::filesystem::path&)>& write);

}  // namespace fuzzyq::distributed::detail

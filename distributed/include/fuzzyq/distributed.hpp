// SPDX-License-Identifier: MIT
#pragma once

// Fuzzy Q-iteration over MPI (docs/DISTRIBUTED.md). The states are split into contiguous blocks,
// one per rank; each rank compiles only its own rows, keeps only its own theta rows and those of
// its ghost states (the states its rows read that another rank owns), sweeps its rows on oneTBB
// threads, and per sweep receives the full theta rows (all actions) of its ghosts: the maximum
// over actions comes after the membership-weighted sum, so nothing smaller would do.
#include <mpi.h>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzyq/checkpoint_files.hpp"
#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq::distributed {

// The states [begin, end) of rank `rank` of `ranks`: contiguous blocks of nearly equal size in
// state order (the first grid dimension slowest), so balanced by rows; the blocks block
// Gauss-Seidel takes when it has `ranks` blocks.
struct StateBlock {
  std::size_t begin = 0;
  std::size_t end = 0;
  [[nodiscard]] std::size_t size() const noexcept { return end - begin; }
};
[[nodiscard]] StateBlock state_block(std::size_t states, int ranks, int rank) noexcept;

// What `variant` runs as on `ranks` ranks: the Jacobi variants and any variant on one rank as
// themselves; the serial and block variants on several ranks as block Gauss-Seidel with one block
// per rank (block_gs, or block_gs_self for the self rule).
[[nodiscard]] Variant variant_on(Variant variant, int ranks) noexcept;

struct DistributedOptions {
  std::optional<Layout> layout;  // how the rows are compiled; empty: auto_layout(problem)
  int threads = 0;               // oneTBB threads per rank; 0: the node's cores over its ranks
  // Next states outside the state bounds are an error whatever the problem's out_of_bounds says
  // (CompileOptions::strict_bounds, --strict-bounds).
  bool strict_bounds = false;
};

// What one rank held and did, for the benchmark tables and results.json.
struct RankReport {
  int rank = 0;
  std::size_t states = 0;        // its own
  std::size_t ghost_states = 0;  // read from other ranks
  std::size_t rows = 0;
  std::size_t interior_rows = 0;   // swept while the ghosts are in flight
  bool stencil = false;            // its table a stencil over a window of theta (else CSR)
  std::size_t theta_states = 0;    // the states theta holds: own, ghosts and, for a stencil, the
                                   // unread states between them in its window
  std::size_t table_bytes = 0;     // its local table
  std::size_t theta_bytes = 0;     // its theta buffers (own and ghost rows, two copies)
  std::size_t halo_bytes = 0;      // sent and received per sweep
  std::size_t messages = 0;        // sent and received per sweep
  double compile_seconds = 0.0;    // sampling its rows and building its local table
  double compute_seconds = 0.0;    // in the row sweeps
  double exchange_seconds = 0.0;   // packing, posting and completing the halo exchange
  double wait_seconds = 0.0;       // of which blocked waiting for it
  double reduce_seconds = 0.0;     // in the delta's allreduce
  int threads = 0;                 // oneTBB threads that ran its sweeps
  std::size_t peak_rss_bytes = 0;  // the process's peak resident memory
};

struct DistributedResult {
  // On every rank: variant, options, iterations, deltas, stop reason; theta stays empty (no rank
  // holds all of it). The Jacobi variants keep their names; serial ones become block_gs /
  // block_gs_self with one block per rank when there are several ranks.
  SolveResult result;
  StateBlock own;                 // this rank's states
  std::vector<double> own_theta;  // their theta rows, own.size() x actions, row-major
  std::vector<RankReport> ranks;  // on rank 0: one per rank
};

// Solves `variant` of `problem` on every rank of `comm` (a collective call).
//  - parallel, parallel_self: Jacobi sweeps, theta bitwise identical to solve() on one process in
//    the same layout, for any number of ranks and threads (each row is summed by the same code in
//    the same order; the maximum reductions are exact).
//  - serial, serial_self, block_gs, block_gs_self: block Gauss-Seidel with one block per rank (in
//    place within a rank, Jacobi across ranks), bitwise identical to solve(block_gs) with as many
//    blocks; on one rank, serial is the serial variant (in C or MATLAB order).
// The iteration loop is the single-process one (fuzzyq/sweep_loop.hpp): the same stop rules and
// failure checks, and
//  - `observer`, called on every rank after every sweep (give it on every rank or on none), its
//    IterationReport::theta the rank's own rows; a stop asked on any rank stops every rank after
//    the same sweep;
//  - `start`, a warm start or a resume: its theta is this rank's own rows (state_block's, states
//    x actions row-major; empty: theta_0 = 0), its iterations and deltas those of the whole
//    solve. A resume from the state a stopped solve left on the same ranks ends bitwise where the
//    uninterrupted one would have.
// A failure on any rank (bad input, a non-finite model value, a non-finite theta) ends every rank
// with the same error, named by the rank where it happened (on_every_rank).
[[nodiscard]] DistributedResult solve_distributed(MPI_Comm comm, const Problem& problem,
                                                  Variant variant, const SolverOptions& options,
                                                  const DistributedOptions& how = {},
                                                  const IterationObserver& observer = {},
                                                  const SolveStart& start = {});

// The whole theta on rank 0 (empty elsewhere): a full-size array, for callers that want it there.
[[nodiscard]] std::vector<double> gather_theta(MPI_Comm comm, const DistributedResult& solved);

// Writes the solution of `solved` (one result per variant) to `dir` as save_solution does, one
// artifact replaced atomically, without any rank holding all of theta: rank 0 makes the
// temporary directory and writes results.json, every rank writes its own rows into each
// theta-<variant>.npy at their offsets (MPI-IO; the directory must be on a file system all ranks
// share). Collective; a failure on any rank is every rank's (on_every_rank).
void save_distributed_solution(MPI_Comm comm, const std::filesystem::path& dir,
                               const Problem& problem, const std::vector<DistributedResult>& solved,
                               const std::string& problem_file = {},
                               std::string_view extra_json = "{}");

// A checkpoint of a distributed solve (collective), in the single-process format
// (fuzzyq/checkpoint_files.hpp, docs/FORMATS.md) and replaced as one artifact like the solution:
// each entry's start.theta is this rank's own rows (state_block's; empty on every rank for a
// variant with no sweep done), written at their offsets, the checksum continued from rank to
// rank. A checkpoint written by one process or by any number of ranks reads back on any number.
void save_distributed_checkpoint(MPI_Comm comm, const std::filesystem::path& dir,
                                 const Problem& problem, const SolverOptions& options,
                                 const std::vector<CheckpointEntry>& entries);
// read_checkpoint's checks on every rank, each reading only its own rows of each theta file (the
// checksum over all of them); the entries' start.theta are this rank's own rows. Collective; a
// failure on any rank is every rank's.
[[nodiscard]] std::vector<CheckpointEntry> read_distributed_checkpoint(
    MPI_Comm comm, const std::filesystem::path& dir, const Problem& problem,
    const SolverOptions& options);

// Runs `work` on every rank of `comm`, then agrees: if it threw on any rank, every rank throws the
// error of the lowest such rank, of the same kind (fuzzyq::InputError, NumericalFailure, IoError,
// ResourceError, std::invalid_argument, else std::runtime_error), its message prefixed
// "rank R of K: ". Collective: every rank must call it at the same point.
void on_every_rank(MPI_Comm comm, const std::function<void()>& work);

}  // namespace fuzzyq::distributed

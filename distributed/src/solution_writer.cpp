// SPDX-License-Identifier: MIT
// save_distributed_solution: the single-process solution format and its atomic replacement, with
// each theta file written by all ranks at once (MPI-IO), so that no rank gathers theta.
#include <fmt/format.h>
#include <mpi.h>

#include <climits>
#include <string>

#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/distributed.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/npy.hpp"
#include "fuzzyq/solution_files.hpp"

namespace fuzzyq::distributed {

namespace {

// Every rank learns whether every rank succeeded.
bool all_ok(MPI_Comm comm, bool ok) {
  int mine = ok ? 1 : 0, all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, comm);
  return all == 1;
}

// One theta file, by every rank: rank 0 its header, each rank its rows at their offset. Agreed
// after each collective step, so that every rank throws at the same point or none does.
void write_theta_file(MPI_Comm comm, const std::string& path, const DistributedResult& solved) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const std::size_t m = solved.result.actions;
  const std::string prefix = npy_matrix_prefix(solved.result.states, m);
  if (solved.own_theta.size() > static_cast<std::size_t>(INT_MAX)) {
    throw std::invalid_argument("a rank's theta block exceeds MPI's int count");
  }
  MPI_File file;
  const int opened =
      MPI_File_open(comm, path.c_str(), MPI_MODE_CREATE | MPI_MODE_WRONLY, MPI_INFO_NULL, &file);
  if (!all_ok(comm, opened == MPI_SUCCESS)) {
    throw IoError(fmt::format("cannot open '{}' for writing on every rank", path));
  }
  int rc = MPI_SUCCESS;
  if (rank == 0) {
    rc = MPI_File_write_at(file, 0, prefix.data(), static_cast<int>(prefix.size()), MPI_CHAR,
                           MPI_STATUS_IGNORE);
  }
  const auto offset =
      static_cast<MPI_Offset>(prefix.size() + solved.own.begin * m * sizeof(double));
  const int wrote = MPI_File_write_at_all(file, offset, solved.own_theta.data(),
                                          static_cast<int>(solved.own_theta.size()), MPI_DOUBLE,
                                          MPI_STATUS_IGNORE);
  const int synced = MPI_File_sync(file);
  const int closed = MPI_File_close(&file);
  const bool ok =
      rc == MPI_SUCCESS && wrote == MPI_SUCCESS && synced == MPI_SUCCESS && closed == MPI_SUCCESS;
  if (!all_ok(comm, ok)) throw IoError(fmt::format("writing '{}' failed on a rank", path));
}

}  // namespace

void save_distributed_solution(MPI_Comm comm, const std::filesystem::path& dir,
                               const Problem& problem, const std::vector<DistributedResult>& solved,
                               const std::string& problem_file, std::string_view extra_json) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::vector<SolveResult> results;
  for (const DistributedResult& s : solved) results.push_back(s.result);
  // The temporary directory's name, from rank 0 to all (empty: rank 0 failed before making it).
  const auto share_path = [&](std::string path) {
    int length = static_cast<int>(path.size());
    MPI_Bcast(&length, 1, MPI_INT, 0, comm);
    path.resize(static_cast<std::size_t>(length));
    MPI_Bcast(path.data(), length, MPI_CHAR, 0, comm);
    return path;
  };
  on_every_rank(comm, [&] {
    if (rank != 0) {
      const std::string tmp = share_path({});
      if (tmp.empty()) return;  // rank 0's error reaches everyone through on_every_rank
      for (std::size_t k = 0; k < solved.size(); ++k) {
        write_theta_file(comm,
                         (std::filesystem::path(tmp) /
                          fmt::format("theta-{}.npy", to_string(results[k].variant)))
                             .string(),
                         solved[k]);
      }
      return;
    }
    bool shared = false;
    try {
      replace_directory(
          dir,
          [](const std::filesystem::path& d) {
            return std::filesystem::exists(d / "results.json");
          },
          [&](const std::filesystem::path& tmp) {
            shared = true;
            (void)share_path(tmp.string());
            // The collective writes first, in the very loop the other ranks run, so that
            // nothing rank 0 alone does can leave them waiting in one; then results.json, whose
            // theta files are already there.
            for (std::size_t k = 0; k < solved.size(); ++k) {
              write_theta_file(
                  comm, (tmp / fmt::format("theta-{}.npy", to_string(results[k].variant))).string(),
                  solved[k]);
            }
            write_solution_files(tmp, problem, results, problem_file, extra_json,
                                 [](const std::filesystem::path&, const SolveResult&) {});
          });
    } catch (...) {
      if (!shared) (void)share_path({});
      throw;
    }
  });
}

}  // namespace fuzzyq::distributed

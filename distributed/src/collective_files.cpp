// SPDX-License-Identifier: MIT
#include "collective_files.hpp"

#include <fmt/format.h>

#include <climits>

#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/npy.hpp"
#include "fuzzyq/theta_checksum.hpp"

namespace fuzzyq::distributed::detail {

bool all_ok(MPI_Comm comm, bool ok) {
  int mine = ok ? 1 : 0, all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, comm);
  return all == 1;
}

void write_theta_rows(MPI_Comm comm, const std::string& path, std::size_t states,
                      std::size_t actions, StateBlock own, std::span<const double> own_theta) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const std::string prefix = npy_matrix_prefix(states, actions);
  if (own_theta.size() > static_cast<std::size_t>(INT_MAX)) {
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
  const auto offset = static_cast<MPI_Offset>(prefix.size() + own.begin * actions * sizeof(double));
  const int wrote =
      MPI_File_write_at_all(file, offset, own_theta.data(), static_cast<int>(own_theta.size()),
                            MPI_DOUBLE, MPI_STATUS_IGNORE);
  const int synced = MPI_File_sync(file);
  const int closed = MPI_File_close(&file);
  const bool ok =
      rc == MPI_SUCCESS && wrote == MPI_SUCCESS && synced == MPI_SUCCESS && closed == MPI_SUCCESS;
  if (!all_ok(comm, ok)) throw IoError(fmt::format("writing '{}' failed on a rank", path));
}

std::uint64_t theta_checksum_of(MPI_Comm comm, std::span<const double> own_theta) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  std::uint64_t sum = kThetaChecksumStart;
  if (rank > 0) MPI_Recv(&sum, 1, MPI_UINT64_T, rank - 1, 0, comm, MPI_STATUS_IGNORE);
  sum = theta_checksum(own_theta, sum);
  if (rank + 1 < ranks) MPI_Send(&sum, 1, MPI_UINT64_T, rank + 1, 0, comm);
  MPI_Bcast(&sum, 1, MPI_UINT64_T, ranks - 1, comm);
  return sum;
}

void replace_directory_together(MPI_Comm comm, const std::filesystem::path& dir,
                                const std::string& marker,
                                const std::function<void(const std::filesystem::path&)>& write) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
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
      write(tmp);
      return;
    }
    bool shared = false;
    try {
      replace_directory(
          dir, [&](const std::filesystem::path& d) { return std::filesystem::exists(d / marker); },
          [&](const std::filesystem::path& tmp) {
            shared = true;
            (void)share_path(tmp.string());
            write(tmp);
          });
    } catch (...) {
      if (!shared) (void)share_path({});
      throw;
    }
  });
}

}  // namespace fuzzyq::distributed::detail

// SPDX-License-Identifier: MIT
// save_distributed_solution: the single-process solution format and its atomic replacement, with
// each theta file written by all ranks at once (MPI-IO), so that no rank gathers theta.
#include <fmt/format.h>
#include <mpi.h>

#include <string>

#include "collective_files.hpp"
#include "fuzzyq/distributed.hpp"
#include "fuzzyq/solution_files.hpp"
#include "fuzzyq/theta_checksum.hpp"

namespace fuzzyq::distributed {

void save_distributed_solution(MPI_Comm comm, const std::filesystem::path& dir,
                               const Problem& problem, const std::vector<DistributedResult>& solved,
                               const std::string& problem_file, std::string_view extra_json) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::vector<SolveResult> results;
  for (const DistributedResult& s : solved) results.push_back(s.result);
  detail::replace_directory_together(
      comm, dir, "results.json", [&](const std::filesystem::path& tmp) {
        // The collective writes first, in the same loop on every rank, so that nothing rank 0 alone
        // does can leave the others waiting in one; then results.json, whose theta files are there.
        std::vector<std::string> checksums;
        for (std::size_t k = 0; k < solved.size(); ++k) {
          const DistributedResult& s = solved[k];
          detail::write_theta_rows(
              comm, (tmp / fmt::format("theta-{}.npy", to_string(results[k].variant))).string(),
              s.result.states, s.result.actions, s.own, s.own_theta);
          checksums.push_back(theta_checksum_hex(detail::theta_checksum_of(comm, s.own_theta)));
        }
        if (rank != 0) return;
        std::size_t k = 0;
        write_solution_files(
            tmp, problem, results, problem_file, extra_json,
            [&](const std::filesystem::path&, const SolveResult&) { return checksums[k++]; });
      });
}

}  // namespace fuzzyq::distributed

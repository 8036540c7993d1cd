// SPDX-License-Identifier: MIT
#include "solve_distributed.hpp"

#include <mpi.h>
#include <spdlog/spdlog.h>

#include <cstdlib>

#include "fuzzyq/distributed.hpp"

namespace fuzzyq::cli {

namespace {
bool started_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_RANK") != nullptr;
}
bool g_active = false;
}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  if (!started_by_mpirun()) return;
  // The sweeps' oneTBB threads never call MPI: only the main thread does.
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  g_active = true;
}

MpiSession::~MpiSession() {
  if (g_active) MPI_Finalize();
}

bool MpiSession::active() noexcept { return g_active; }

int MpiSession::rank() noexcept {
  int rank = 0;
  if (g_active) MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int MpiSession::ranks() noexcept {
  int ranks = 1;
  if (g_active) MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  return ranks;
}

void on_every_rank(const std::function<void()>& work) {
  if (!g_active) {
    work();
    return;
  }
  distributed::on_every_rank(MPI_COMM_WORLD, work);
}

DistributedSolve solve_distributed(const Problem& problem, const std::vector<Variant>& variants,
                                   const SolverOptions& options, std::optional<Layout> layout,
                                   int threads) {
  DistributedSolve out;
  out.record = nlohmann::json::object();
  for (Variant v : variants) {
    distributed::DistributedResult r =
        distributed::solve_distributed(MPI_COMM_WORLD, problem, v, options, {layout, threads});
    if (r.result.variant != v && MpiSession::rank() == 0) {
      spdlog::warn("{} on {} ranks is block Gauss-Seidel with one block per rank: {}", to_string(v),
                   MpiSession::ranks(), to_string(r.result.variant));
    }
    nlohmann::json ranks = nlohmann::json::array();
    for (const distributed::RankReport& k : r.ranks) {
      ranks.push_back({{"rank", k.rank},
                       {"states", k.states},
                       {"ghost_states", k.ghost_states},
                       {"rows", k.rows},
                       {"interior_rows", k.interior_rows},
                       {"table_bytes", k.table_bytes},
                       {"theta_bytes", k.theta_bytes},
                       {"halo_bytes_per_sweep", k.halo_bytes},
                       {"messages_per_sweep", k.messages},
                       {"threads", k.threads},
                       {"seconds",
                        {{"compile", k.compile_seconds},
                         {"compute", k.compute_seconds},
                         {"exchange", k.exchange_seconds},
                         {"wait", k.wait_seconds},
                         {"reduce", k.reduce_seconds}}},
                       {"peak_rss_bytes", k.peak_rss_bytes}});
    }
    out.record[std::string(to_string(r.result.variant))] = {{"ranks", ranks}};
    out.results.push_back(r.result);
    out.solved.push_back(std::move(r));
  }
  return out;
}

void save_distributed(const std::filesystem::path& dir, const Problem& problem,
                      const DistributedSolve& solve, const std::string& problem_file,
                      std::string_view extra_json) {
  distributed::save_distributed_solution(MPI_COMM_WORLD, dir, problem, solve.solved, problem_file,
                                         extra_json);
}

}  // namespace fuzzyq::cli

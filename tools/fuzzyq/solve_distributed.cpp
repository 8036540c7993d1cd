// SPDX-License-Identifier: MIT
#include "solve_distributed.hpp"

#include <mpi.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>

#include "checkpointer.hpp"
#include "cli_parse.hpp"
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
  distributed::on_every_rank(MPI_COMM_WORLD, [&] {
    try {
      work();
    } catch (const UsageError& e) {
      // The ranks agree on the library's error kinds; a usage error keeps its status (2) as the
      // kind the command line maps to it.
      throw std::invalid_argument(e.what());
    }
  });
}

DistributedSolve solve_distributed(const Problem& problem, const std::vector<Variant>& variants,
                                   const SolverOptions& options,
                                   const distributed::DistributedOptions& how,
                                   const DistributedRun& run) {
  const int rank = MpiSession::rank(), ranks = MpiSession::ranks();
  // Every variant's state as the checkpoints record it: those done, the one under way, and those
  // not begun (no sweep, no theta on any rank).
  std::vector<CheckpointEntry> entries;
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const Variant v = distributed::variant_on(variants[k], ranks);
    entries.push_back(
        {v, is_block(v) ? ranks : 1, k < run.starts.size() ? run.starts[k] : SolveStart{}});
  }
  using Clock = std::chrono::steady_clock;
  auto last_write = Clock::now();
  const auto write_checkpoint = [&] {
    distributed::save_distributed_checkpoint(MPI_COMM_WORLD, run.checkpoint, problem, options,
                                             entries);
    last_write = Clock::now();
    spdlog::debug("checkpoint written to {}", run.checkpoint.string());
  };
  const SignalStop signals;
  DistributedSolve out;
  out.record = nlohmann::json::object();
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const Variant v = variants[k];
    CheckpointEntry& entry = entries[k];
    std::vector<double> deltas = entry.start.deltas;
    const IterationObserver observer = [&](const IterationReport& r) {
      if (rank == 0 && run.progress) (void)run.progress(r);
      deltas.push_back(r.delta);
      if (!run.checkpoint.empty()) {
        // Rank 0's clock decides for all: every rank writes the checkpoint after the same sweep.
        int due = rank == 0 && std::chrono::duration<double>(Clock::now() - last_write).count() >=
                                   run.checkpoint_every;
        MPI_Bcast(&due, 1, MPI_INT, 0, MPI_COMM_WORLD);
        if (due != 0) {
          entry.start = {r.theta(), r.iteration, deltas};
          write_checkpoint();
        }
      }
      return SignalStop::received() != 0 ? ObserverAction::stop : ObserverAction::proceed;
    };
    distributed::DistributedResult r = distributed::solve_distributed(
        MPI_COMM_WORLD, problem, v, options, how, observer, entry.start);
    entry.start = {r.own_theta, r.result.iterations, r.result.deltas};
    if (r.result.stop_reason == StopReason::stopped_by_observer) {
      // Agreed by every rank in the solve's loop; the signal may have reached only some.
      int signal = SignalStop::received(), any = 0;
      MPI_Allreduce(&signal, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
      if (!run.checkpoint.empty()) write_checkpoint();
      std::string where;
      for (const CheckpointEntry& e : entries) {
        where += fmt::format("{}{} after sweep {}", where.empty() ? "" : ", ", to_string(e.variant),
                             e.start.iterations);
      }
      throw_interrupted(any, where, run.checkpoint);
    }
    if (r.result.variant != v && rank == 0) {
      spdlog::warn("{} on {} ranks is block Gauss-Seidel with one block per rank: {}", to_string(v),
                   ranks, to_string(r.result.variant));
    }
    nlohmann::json ranks = nlohmann::json::array();
    for (const distributed::RankReport& k : r.ranks) {
      ranks.push_back({{"rank", k.rank},
                       {"states", k.states},
                       {"ghost_states", k.ghost_states},
                       {"rows", k.rows},
                       {"interior_rows", k.interior_rows},
                       {"table_form", k.stencil ? "stencil" : "csr"},
                       {"theta_states", k.theta_states},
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
  // The final state, so that a capped solve continues with a raised --max-iter.
  if (!run.checkpoint.empty()) write_checkpoint();
  return out;
}

std::vector<CheckpointEntry> read_distributed_checkpoint(const std::filesystem::path& dir,
                                                         const Problem& problem,
                                                         const SolverOptions& options) {
  return distributed::read_distributed_checkpoint(MPI_COMM_WORLD, dir, problem, options);
}

void save_distributed(const std::filesystem::path& dir, const Problem& problem,
                      const DistributedSolve& solve, const std::string& problem_file,
                      std::string_view extra_json) {
  distributed::save_distributed_solution(MPI_COMM_WORLD, dir, problem, solve.solved, problem_file,
                                         extra_json);
}

}  // namespace fuzzyq::cli

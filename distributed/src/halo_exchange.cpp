// SPDX-License-Identifier: MIT
#include "halo_exchange.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>

namespace fuzzyq::distributed::detail {

namespace {
constexpr int kHaloTag = 7001;

int owner_of(const std::vector<StateBlock>& blocks, std::size_t state) {
  const auto it = std::upper_bound(blocks.begin(), blocks.end(), state,
                                   [](std::size_t s, const StateBlock& b) { return s < b.end; });
  return static_cast<int>(it - blocks.begin());
}
}  // namespace

HaloExchange::HaloExchange(MPI_Comm comm, const LocalTable& table,
                           const std::vector<StateBlock>& blocks, kernels::ThetaLayout layout)
    : comm_(comm),
      actions_(table.actions),
      own_row_(table.own_offset()),
      layout_(layout),
      theta_states_(table.theta_states()) {
  for (std::size_t g = 0; g < table.ghosts.size(); ++g) ghost_row_.push_back(table.ghost_row(g));
  const int ranks = static_cast<int>(blocks.size());
  // What this rank reads from each owner: a contiguous run of the ascending ghost list.
  std::vector<int> want(static_cast<std::size_t>(ranks), 0);
  for (std::size_t g = 0; g < table.ghosts.size();) {
    const int owner = owner_of(blocks, table.ghosts[g]);
    std::size_t end = g;
    while (end < table.ghosts.size() &&
           table.ghosts[end] < blocks[static_cast<std::size_t>(owner)].end)
      ++end;
    recv_rank_.push_back(owner);
    recv_first_.push_back(g);
    recv_count_.push_back(end - g);
    bool consecutive = layout == kernels::ThetaLayout::row_major;
    for (std::size_t h = g; h < end; ++h)
      consecutive = consecutive && ghost_row_[h] == ghost_row_[g] + (h - g);
    recv_buffer_.emplace_back(consecutive ? 0 : (end - g) * actions_);
    want[static_cast<std::size_t>(owner)] = static_cast<int>(end - g);
    g = end;
  }
  // Each owner learns who reads which of its states.
  std::vector<int> asked(static_cast<std::size_t>(ranks), 0);
  MPI_Alltoall(want.data(), 1, MPI_INT, asked.data(), 1, MPI_INT, comm);
  std::vector<int> send_displ(static_cast<std::size_t>(ranks), 0),
      recv_displ(static_cast<std::size_t>(ranks), 0);
  std::vector<std::int64_t> wanted_states;
  for (std::size_t k = 0; k < recv_rank_.size(); ++k) {
    for (std::size_t g = recv_first_[k]; g < recv_first_[k] + recv_count_[k]; ++g)
      wanted_states.push_back(static_cast<std::int64_t>(table.ghosts[g]));
  }
  for (int k = 1; k < ranks; ++k) {
    const auto i = static_cast<std::size_t>(k);
    send_displ[i] = send_displ[i - 1] + want[i - 1];
    recv_displ[i] = recv_displ[i - 1] + asked[i - 1];
  }
  std::vector<std::int64_t> asked_states(
      static_cast<std::size_t>(recv_displ.back() + asked.back()));
  MPI_Alltoallv(wanted_states.data(), want.data(), send_displ.data(), MPI_INT64_T,
                asked_states.data(), asked.data(), recv_displ.data(), MPI_INT64_T, comm);
  for (int k = 0; k < ranks; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (asked[i] == 0) continue;
    send_rank_.push_back(k);
    std::vector<std::int32_t> states;
    for (int n = 0; n < asked[i]; ++n) {
      const auto global =
          static_cast<std::size_t>(asked_states[static_cast<std::size_t>(recv_displ[i] + n)]);
      states.push_back(static_cast<std::int32_t>(global - table.own.begin));
    }
    send_buffer_.emplace_back(states.size() * actions_);
    send_states_.push_back(std::move(states));
  }
  requests_.resize(recv_rank_.size() + send_rank_.size());
}

HaloExchange::~HaloExchange() = default;

std::size_t HaloExchange::bytes_per_exchange() const noexcept {
  std::size_t states = 0;
  for (std::size_t c : recv_count_) states += c;
  for (const auto& s : send_states_) states += s.size();
  return states * actions_ * sizeof(double);
}

void HaloExchange::start(std::span<double> theta) {
  theta_ = theta.data();
  std::size_t q = 0;
  for (std::size_t k = 0; k < recv_rank_.size(); ++k) {
    double* into = recv_buffer_[k].empty() ? theta.data() + ghost_row_[recv_first_[k]] * actions_
                                           : recv_buffer_[k].data();
    MPI_Irecv(into, static_cast<int>(recv_count_[k] * actions_), MPI_DOUBLE, recv_rank_[k],
              kHaloTag, comm_, &requests_[q++]);
  }
  for (std::size_t k = 0; k < send_rank_.size(); ++k) {
    std::vector<double>& buffer = send_buffer_[k];
    const std::vector<std::int32_t>& states = send_states_[k];
    for (std::size_t n = 0; n < states.size(); ++n) {
      const std::size_t s = own_row_ + static_cast<std::size_t>(states[n]);
      for (std::size_t a = 0; a < actions_; ++a) buffer[n * actions_ + a] = theta[at(s, a)];
    }
    MPI_Isend(buffer.data(), static_cast<int>(buffer.size()), MPI_DOUBLE, send_rank_[k], kHaloTag,
              comm_, &requests_[q++]);
  }
}

double HaloExchange::finish() {
  const auto start = std::chrono::steady_clock::now();
  MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (std::size_t k = 0; k < recv_rank_.size(); ++k) {
    const std::vector<double>& buffer = recv_buffer_[k];
    for (std::size_t n = 0; n * actions_ < buffer.size(); ++n) {
      const std::size_t s = ghost_row_[recv_first_[k] + n];
      for (std::size_t a = 0; a < actions_; ++a) theta_[at(s, a)] = buffer[n * actions_ + a];
    }
  }
  return waited;
}

}  // namespace fuzzyq::distributed::detail

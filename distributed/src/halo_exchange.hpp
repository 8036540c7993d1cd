// SPDX-License-Identifier: MIT
#pragma once

// The per-sweep exchange of ghost theta rows. Built once after the compile: each rank tells every
// owner which of its states it reads (an all-to-all of the ghost lists), so that each knows what
// to send whom. Per sweep, start() posts a receive per owner straight into the ghost rows of theta
// (the ghosts are ascending, so each owner's are contiguous) and sends each reader its states'
// rows; finish() waits for all of them.
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "local_table.hpp"

namespace fuzzyq::distributed::detail {

class HaloExchange {
 public:
  // Collective over comm. blocks[k] are rank k's states.
  HaloExchange(MPI_Comm comm, const LocalTable& table, const std::vector<StateBlock>& blocks);
  HaloExchange(const HaloExchange&) = delete;
  HaloExchange& operator=(const HaloExchange&) = delete;
  ~HaloExchange();

  // Sends the own rows others read from theta and receives the ghost rows into it; theta must not
  // change until finish() returns.
  void start(std::span<double> theta);
  // Returns the seconds spent blocked.
  double finish();

  [[nodiscard]] std::size_t bytes_per_exchange() const noexcept;
  [[nodiscard]] std::size_t messages_per_exchange() const noexcept {
    return recv_rank_.size() + send_rank_.size();
  }

 private:
  MPI_Comm comm_;
  std::size_t actions_, own_states_;
  std::vector<int> recv_rank_;
  std::vector<std::size_t> recv_first_, recv_count_;  // in the ghost list
  std::vector<int> send_rank_;
  std::vector<std::vector<std::int32_t>> send_states_;  // local own states, per reader
  std::vector<std::vector<double>> send_buffer_;
  std::vector<MPI_Request> requests_;
};

}  // namespace fuzzyq::distributed::detail

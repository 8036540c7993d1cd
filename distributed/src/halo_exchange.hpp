// SPDX-License-Identifier: MIT
#pragma once

// The per-sweep exchange of ghost theta rows. Built once after the compile: each rank tells every
// owner which of its states it reads (an all-to-all of the ghost lists), so that each knows what
// to send whom. Per sweep, start() posts a receive per owner and sends each reader its states'
// rows; finish() waits for all of them. A receive goes straight into theta where that owner's
// ghosts are consecutive rows of it (the CSR table's own-first numbering: always), else into a
// buffer that finish() copies to their rows (the stencil's window, where states nobody reads lie
// between the ghosts).
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzzyq/kernels/theta_layout.hpp"
#include "local_table.hpp"

namespace fuzzyq::distributed::detail {

class HaloExchange {
 public:
  // Collective over comm. blocks[k] are rank k's states; theta holds the table's
  // theta_states() states in `layout` (split9: each state's 9 values in two places, so the rows
  // are packed and unpacked by position).
  HaloExchange(MPI_Comm comm, const LocalTable& table, const std::vector<StateBlock>& blocks,
               kernels::ThetaLayout layout = kernels::ThetaLayout::row_major);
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
  // Where theta holds action a of its state (row) s.
  [[nodiscard]] std::size_t at(std::size_t s, std::size_t a) const noexcept {
    return kernels::theta_position(layout_, theta_states_, actions_, s, a);
  }

  MPI_Comm comm_;
  std::size_t actions_, own_row_;  // theta's row of the first own state
  kernels::ThetaLayout layout_;
  std::size_t theta_states_;
  std::vector<int> recv_rank_;
  std::vector<std::size_t> recv_first_, recv_count_;  // in the ghost list
  std::vector<std::size_t> ghost_row_;                // theta's row of each ghost
  std::vector<std::vector<double>> recv_buffer_;      // empty where received in place
  double* theta_ = nullptr;                           // start()'s, for finish()'s copies
  std::vector<int> send_rank_;
  std::vector<std::vector<std::int32_t>> send_states_;  // local own states, per reader
  std::vector<std::vector<double>> send_buffer_;
  std::vector<MPI_Request> requests_;
};

}  // namespace fuzzyq::distributed::detail

// SPDX-License-Identifier: MIT
#pragma once

// One rank's rows as a CSR table over local state numbers: its own states first (local state i is
// global state own.begin + i), then its ghost states in ascending global order. The kernels sweep
// it as they sweep any CSR table; theta holds (own + ghost) states x actions.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/distributed.hpp"
#include "fuzzyq/kernels/csr_view.hpp"
#include "fuzzyq/problem.hpp"

namespace fuzzyq::distributed::detail {

struct LocalTable {
  StateBlock own;
  std::size_t actions = 0;
  Layout layout = Layout::csr;
  std::vector<std::size_t> ghosts;  // the global state of local state own.size() + g, ascending
  std::vector<std::uint64_t> row_ptr;
  std::vector<std::int32_t> col;    // local states
  std::vector<double> weight;       // csr and stencil
  std::vector<float> weight_float;  // csr-float
  std::vector<double> reward;
  std::vector<std::uint8_t> terminal;
  // The longest run of rows that read no ghost: swept while the ghosts are in flight.
  std::size_t interior_begin = 0;
  std::size_t interior_end = 0;

  [[nodiscard]] std::size_t rows() const noexcept { return reward.size(); }
  [[nodiscard]] std::size_t local_states() const noexcept { return own.size() + ghosts.size(); }
  [[nodiscard]] std::size_t bytes() const noexcept;
  [[nodiscard]] kernels::CsrView view() const noexcept;
  [[nodiscard]] kernels::CsrViewFloat view_float() const noexcept;
};

// Samples the model for the rows of `own` only and builds them in `layout`'s arithmetic: CSR rows
// hold the partition's memberships as build_csr stores them (float weights for csr-float); stencil
// rows are expanded into their 2^d corners, with the weights formed and ordered as the stencil
// kernels form them (kernels::stencil_corners), so that every row sums exactly as in a
// single-process solve. Terminal rows hold no entries (their value is their reward).
[[nodiscard]] LocalTable compile_local(const Problem& problem, Layout layout, StateBlock own,
                                       int threads);

}  // namespace fuzzyq::distributed::detail

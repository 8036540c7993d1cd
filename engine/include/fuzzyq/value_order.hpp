// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzzyq/compiled_model.hpp"

namespace fuzzyq {

// How value_order groups the states: slices of `states` consecutive states, each in runs of `run`
// (a divisor of it).
struct ValueSlices {
  std::size_t states = 1;
  std::size_t run = 1;
};

// The visit order of SerialOrder::value: the states in the order the value flows, so that a
// Gauss-Seidel sweep carries a change from the states a trajectory reaches to the states it comes
// from in one sweep instead of one step of the dynamics per sweep (docs/PERFORMANCE.md, the
// certified bound). The value of state i is max_j theta[i, j] of a row-major theta (states x
// actions; empty: all zero, which gives index order; a state without a finite value is refused).
// The slices are taken in decreasing order of their largest value, the runs of a slice likewise and
// the states of a run in decreasing value; ties keep index order. A sort within runs keeps a
// sweep's reads of the table and of theta within a few cache lines of the last state's, where a
// whole sort scatters them over the grid for few sweeps less (docs/DESIGN.md, the value order).
[[nodiscard]] std::vector<std::int32_t> value_order(std::span<const double> theta,
                                                    std::size_t states, std::size_t actions,
                                                    ValueSlices slices);

// The slices value_order takes on a grid: runs along the last dimension, slices of the trailing
// dimensions whose states number at most kValueSliceStates (at least the last one); without a
// shape (a CSR table) one slice of runs of one state, a whole sort.
inline constexpr std::size_t kValueSliceStates = 4096;
[[nodiscard]] ValueSlices value_slices(const GridShape* shape, std::size_t states);

// std::invalid_argument naming the first state that makes `order` no permutation of [0, states)
// (outside them, or twice), or its length: for an order a resume was given.
void check_visit_order(std::span<const std::int32_t> order, std::size_t states);

// The same states regrouped by block Gauss-Seidel's blocks (kernels::BlockOrder): block b's
// states [b N / blocks, (b + 1) N / blocks) at those positions, in the order `order` gives them.
// std::invalid_argument naming the state when `order` is not a permutation of [0, N), or for 0 or
// more than N blocks.
[[nodiscard]] std::vector<std::int32_t> order_within_blocks(std::span<const std::int32_t> order,
                                                            std::size_t blocks);

}  // namespace fuzzyq

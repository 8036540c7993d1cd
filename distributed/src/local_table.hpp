// SPDX-License-Identifier: MIT
#pragma once

// One rank's rows, in one of two forms. theta holds theta_states() states x actions; the rank's
// own state i is its row own_offset() + i, ghost g its row ghost_row(g).
//  - A stencil (the stencil layout, when it is the smaller): the rows as one process's stencil
//    table holds them, their bases counted from the rank's first own state, and theta a window of
//    the global states [window_begin, window_begin + theta_states()) that holds every state read.
//    The kernels read theta at the own states' row (a negative base reaches below it).
//  - CSR over local state numbers: own states first, then the ghosts in ascending global order
//    (window_begin unused); the stencil layout's rows are expanded into their 2^d corners.
// A stochastic model's rows (samples > 1) are K sub-rows each, node-major: sub-row s * rows() + r
// of the arrays below is row r at disturbance node s (as StochasticTable holds them), in the
// stencil form only; rows() counts rows, the arrays sub-rows.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/distributed.hpp"
#include "fuzzyq/kernels/csr_view.hpp"
#include "fuzzyq/kernels/expected_stencil_view.hpp"
#include "fuzzyq/kernels/stencil_view.hpp"
#include "fuzzyq/problem.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq::distributed::detail {

struct LocalTable {
  StateBlock own;
  std::size_t actions = 0;
  Layout layout = Layout::csr;
  bool stencil = false;             // which form (above)
  std::vector<std::size_t> ghosts;  // the global states read that another rank owns, ascending
  std::vector<double> reward;
  std::vector<std::uint8_t> terminal;
  // CSR
  std::vector<std::uint64_t> row_ptr;
  std::vector<std::int32_t> col;    // local states
  std::vector<double> weight;       // csr and expanded stencil
  std::vector<float> weight_float;  // csr-float
  // Stencil
  std::size_t window_begin = 0;
  std::size_t window_states = 0;
  std::vector<std::int64_t> strides, wrap_strides;
  std::vector<std::int32_t> base;  // from own.begin
  std::vector<double> frac;
  std::vector<std::uint8_t> wrap;
  // The longest run of rows that read no ghost: swept while the ghosts are in flight.
  std::size_t interior_begin = 0;
  std::size_t interior_end = 0;
  // A stochastic model's nodes a row and their probabilities (empty: deterministic).
  std::size_t samples = 1;
  std::vector<double> probability;
  // What this rank's sampling found outside the state bounds, for report_bounds: the counts, the
  // first's words, and where it stands among every rank's sub-rows in a single process's order
  // (node-major, then row; the largest value when there is none).
  BoundsCount bounds;
  std::string first_outside;
  std::uint64_t first_outside_at = UINT64_MAX;

  [[nodiscard]] std::size_t rows() const noexcept { return reward.size() / samples; }
  [[nodiscard]] std::size_t theta_states() const noexcept {
    return stencil ? window_states : own.size() + ghosts.size();
  }
  [[nodiscard]] std::size_t own_offset() const noexcept {
    return stencil ? own.begin - window_begin : 0;
  }
  [[nodiscard]] std::size_t ghost_row(std::size_t g) const noexcept {
    return stencil ? ghosts[g] - window_begin : own.size() + g;
  }
  [[nodiscard]] std::size_t bytes() const noexcept;
  [[nodiscard]] kernels::CsrView view() const noexcept;
  [[nodiscard]] kernels::CsrViewFloat view_float() const noexcept;
  [[nodiscard]] kernels::StencilView stencil_view() const noexcept;  // the sub-rows, K > 1
  [[nodiscard]] kernels::ExpectedStencilView expected_view() const noexcept;
};

// Samples the model for the rows of `own` only and builds them in `layout`'s arithmetic: CSR rows
// hold the partition's memberships as build_csr stores them (float weights for csr-float); the
// stencil layout's rows stay a stencil over a window of theta, or, where that window's theta
// would cost more memory than expanding them (a first dimension periodic across the ranks' slabs,
// say), are expanded into their 2^d corners with the weights formed and ordered as the stencil
// kernels form them (kernels::stencil_corners). Either way every row sums exactly as in a
// single-process solve. Terminal rows hold no entries (their value is their reward). A stochastic
// model's sub-rows stay a stencil (the only form its sweeps take); the ghosts are every sub-row's.
// The out-of-bounds next states are not reported here, since each rank sees its own: see below.
[[nodiscard]] LocalTable compile_local(const Problem& problem, Layout layout, StateBlock own,
                                       int threads);

// The out-of-bounds report of every rank's compile as a single process gives it
// (report_out_of_bounds): the counts summed and the first the lowest in a single process's order,
// reported by the rank that sampled it alone; `strict` makes it an error whatever the problem
// says. Collective over `comm`, inside on_every_rank: an error raised there reaches every rank.
void report_bounds(const Problem& problem, const LocalTable& table, bool strict, MPI_Comm comm);

}  // namespace fuzzyq::distributed::detail

// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/problem.hpp"

namespace fuzzyq {

// Progress of the model calls: reported about twice a second from a worker thread, one call at a
// time, and once more when every row is done.
struct CompileProgress {
  std::size_t rows_done;
  std::size_t rows_total;
  double seconds;
};

struct CompileOptions {
  int threads = 0;                                          // 0: all cores
  std::optional<Layout> layout;                             // empty: auto_layout(problem)
  std::function<void(const CompileProgress&)> on_progress;  // optional
  // Optional: asked before each block of model calls; once it returns true the compile throws
  // fuzzyq::Cancelled (Ctrl-C in Python during a long compile of a model written there).
  std::function<bool()> stop_requested;
  // Next states outside the state bounds are an error whatever the problem's out_of_bounds says
  // (--strict-bounds, strict_bounds=True).
  bool strict_bounds = false;
  // Optional: receives the out-of-bounds warning instead of the log (Python makes it a warning of
  // its own).
  std::function<void(const std::string&)> on_warning;
};

// The non-terminal next states a sampling found outside the model's state bounds (a periodic
// dimension has none: it wraps), and the lowest row of them with the dimension it left by.
struct BoundsCount {
  std::size_t outside = 0;
  std::size_t checked = 0;  // the non-terminal rows
  std::size_t first_row = 0;
  std::size_t first_dim = 0;
};

// f(x_i, u_j), rho(x_i, u_j) and the terminal flag for every row r = i * actions + j: the model's
// part of compiling, kept apart so that one sampling can feed several layouts. A stochastic model
// (one of several disturbance nodes, Model::noise) has `samples` = K sub-rows per row, node-major:
// sub-row q = s * R + r (R = states x actions, the rows sampled) is row r at node s, of probability
// probability[s], so that each node's sub-rows are a deterministic table's rows. Every array below
// is indexed by sub-row (K = 1: by row).
struct ModelSamples {
  std::size_t first_state = 0;  // sub-row q is state first_state + (q % R) / actions
  std::size_t states = 0;
  std::size_t actions = 0;
  std::size_t dims = 0;
  std::size_t samples = 1;
  std::vector<double> probability;  // K entries when K > 1, else empty
  std::vector<double> next;         // sub-rows x dims
  std::vector<double> reward;
  std::vector<std::uint8_t> terminal;
  bool any_terminal = false;
  BoundsCount bounds;

  [[nodiscard]] std::size_t rows() const noexcept { return reward.size(); }  // sub-rows
  [[nodiscard]] std::size_t state_of(std::size_t q) const noexcept {
    return first_state + (q % (states * actions)) / actions;
  }
  [[nodiscard]] std::size_t action_of(std::size_t q) const noexcept { return q % actions; }
  [[nodiscard]] std::size_t node_of(std::size_t q) const noexcept { return q / (states * actions); }
};

// What the problem's out_of_bounds (or options.strict_bounds) asks for the next states `samples`
// found outside the state bounds: nothing when there are none or it says ignore, else a warning
// (options.on_warning, or the log) or fuzzyq::InputError, each with the count, the share and the
// first sample. compile_model and the distributed compile call it; a check that only recomputes
// rows (verification) does not.
void report_out_of_bounds(const Problem& problem, const ModelSamples& samples,
                          const CompileOptions& options);
// The same in two parts, for samples taken apart (the distributed compile's ranks): the words for
// the first next state outside the bounds that `samples` found (bounds.first_row; empty when there
// is none), and the report of `count` next states outside whose first is so described.
[[nodiscard]] std::string first_out_of_bounds(const Problem& problem, const ModelSamples& samples);
void report_out_of_bounds(const Problem& problem, const BoundsCount& count,
                          const std::string& first, const CompileOptions& options);

// Calls the model once for every (center, action) (and disturbance node), in parallel on oneTBB.
// Throws fuzzyq::InputError naming the state and action when the model returns a non-finite next
// state or reward (the problem is not defined there).
[[nodiscard]] ModelSamples sample_model(const Problem& problem, const CompileOptions& options = {});
// The same for the states [first_state, end_state) only: the rows one process of a distributed
// solve compiles (std::invalid_argument for a range outside the partition).
[[nodiscard]] ModelSamples sample_model(const Problem& problem, const CompileOptions& options,
                                        std::size_t first_state, std::size_t end_state);

// The layouts built from samples (memberships are computed in parallel).
template <class Weight>
[[nodiscard]] CsrTable<Weight> build_csr(const ModelSamples& samples,
                                         const ProductPartition& partition, int threads = 0);
[[nodiscard]] StencilTable build_stencil(const ModelSamples& samples,
                                         const ProductPartition& partition, int threads = 0);
// The samples of a stochastic model (samples.samples > 1): its sub-rows in the stencil layout.
[[nodiscard]] StochasticTable build_stochastic(const ModelSamples& samples,
                                               const ProductPartition& partition, int threads = 0);

// The stencil when the partition allows it (a product of at most 8 triangular partitions), CSR
// otherwise.
[[nodiscard]] Layout auto_layout(const Problem& problem);

// An upper bound on the bytes of the compiled model in `layout`, and on the peak memory while
// compiling it (the samples live until the layout is built), computed before anything is built.
struct MemoryEstimate {
  std::size_t table_bytes;
  std::size_t peak_bytes;
};
[[nodiscard]] MemoryEstimate estimate_memory(const Problem& problem, Layout layout);

// sample_model, then the chosen layout; logs rows, bytes and seconds through spdlog.
[[nodiscard]] CompiledModel compile_model(const Problem& problem,
                                          const CompileOptions& options = {});

// The general CSR layout with double weights, as compile_model with Layout::csr but without its
// log lines.
[[nodiscard]] TransitionTable compile_transitions(const Problem& problem,
                                                  const CompileOptions& options = {});

}  // namespace fuzzyq

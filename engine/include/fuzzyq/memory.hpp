// SPDX-License-Identifier: MIT
#pragma once

// What a solve will hold in memory, estimated before anything is allocated, and what the machine
// has: so that a grid too large is refused up front with both numbers, instead of growing until
// the kernel kills the process.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solve_plan.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq {

// The memory this process may still take: Linux's MemAvailable (/proc/meminfo), or the free
// physical pages elsewhere, and at most what is left under an address-space limit (RLIMIT_AS,
// `ulimit -v`); 0 when none is known.
[[nodiscard]] std::size_t available_memory_bytes();

// A size as the command line and Python write it: a positive number of bytes, or with K, M, G or T
// (KiB...: powers of 1024), "8G"; at least one byte and at most an exabyte. std::invalid_argument
// naming the text otherwise.
[[nodiscard]] std::size_t parse_memory_size(const std::string& text);

// ResourceError, with `need` and its parts (`detail`) named, when `need` is above `limit` (given:
// `limit_name` says where it came from, "--max-memory 8G") or, without one, above the memory
// available (whose message says that `limit_name` sets the limit; nothing when it is empty). Before
// anything large is allocated: a refusal, not a kill.
void check_memory(std::size_t need, const std::string& detail, std::optional<std::size_t> limit,
                  const std::string& limit_name);

// The peak bytes of compiling `problem` in `layout` and solving it with `variants` side by side
// (each holds two theta buffers and its result, a Jacobi variant in cell order its cell form),
// with the parts named in `detail` ("table 1.2 GiB, samples 0.8 GiB, ...").
struct MemoryNeed {
  std::size_t bytes = 0;
  std::string detail;
};
[[nodiscard]] MemoryNeed solve_memory_need(const Problem& problem, Layout layout,
                                           const std::vector<Variant>& variants,
                                           const SolverOptions& options);

// The same for a whole plan (solve_plan.hpp): its variants side by side, and, when it starts from
// a coarser grid, that grid's solve too (its own table and thetas, built while the fine table is
// held: the two added).
[[nodiscard]] MemoryNeed plan_memory_need(const Problem& problem, Layout layout,
                                          const SolvePlan& plan);

// The peak bytes of evaluating `policies` policies from `starts` starts of a `state_dim`-D model
// and keeping every start's outcome (evaluate's JSON and CSV hold one entry per start and policy).
// `starts` may be the unchecked product of a start grid's counts: SIZE_MAX means it overflowed,
// and the need is then SIZE_MAX too.
[[nodiscard]] MemoryNeed evaluation_memory_need(std::size_t starts, std::size_t state_dim,
                                                std::size_t policies);

}  // namespace fuzzyq

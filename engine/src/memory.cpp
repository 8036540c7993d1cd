// SPDX-License-Identifier: MIT
#include "fuzzyq/memory.hpp"

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/kernels/cell_table.hpp"
#include "fuzzyq/noise.hpp"
#include "fuzzyq/warm_start.hpp"
#include "sweep_planner.hpp"

namespace fuzzyq {

std::size_t parse_memory_size(const std::string& text) {
  std::size_t end = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &end);
  } catch (const std::exception&) {
    end = 0;
  }
  const std::string suffix = text.substr(end);
  double scale = 1.0;
  if (suffix == "K" || suffix == "KiB") scale = 1024.0;
  if (suffix == "M" || suffix == "MiB") scale = 1024.0 * 1024.0;
  if (suffix == "G" || suffix == "GiB") scale = 1024.0 * 1024.0 * 1024.0;
  if (suffix == "T" || suffix == "TiB") scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  const bool known = suffix.empty() || scale > 1.0;
  // At least one byte (fuzz_cli_parse found ".3" read as 0 bytes) and at most an exabyte.
  if (end == 0 || !known || !(value * scale >= 1.0) || !std::isfinite(value * scale) ||
      value * scale > 1e18) {
    throw std::invalid_argument(fmt::format(
        "'{}' is not a size (a positive number of bytes, or with K, M, G or T: 8G)", text));
  }
  return static_cast<std::size_t>(value * scale);
}

void check_memory(std::size_t need, const std::string& detail, std::optional<std::size_t> limit,
                  const std::string& limit_name) {
  const double gib = 1024.0 * 1024.0 * 1024.0;
  if (limit) {
    if (need > *limit) {
      throw ResourceError(fmt::format("this needs about {:.2f} GiB ({}), more than {}",
                                      static_cast<double>(need) / gib, detail, limit_name));
    }
    return;
  }
  const std::size_t available = available_memory_bytes();
  if (available > 0 && need > available) {
    const std::string advice =
        limit_name.empty()
            ? std::string()
            : fmt::format("; use a smaller grid, or {} to set the limit yourself", limit_name);
    throw ResourceError(fmt::format(
        "this needs about {:.2f} GiB ({}), more than the {:.2f} GiB of "
        "memory available{}",
        static_cast<double>(need) / gib, detail, static_cast<double>(available) / gib, advice));
  }
}

namespace {
double gib(std::size_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0 * 1024.0); }
}  // namespace

namespace {

// A "Key:   N kB" line of a /proc file, in bytes; 0 when it is not there.
std::size_t proc_kib_field(const char* file, std::string_view key) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() > key.size() && line.compare(0, key.size(), key) == 0) {
      std::istringstream fields(line.substr(key.size()));
      std::size_t kib = 0;
      if (fields >> kib) return kib * 1024;
    }
  }
  return 0;
}

}  // namespace

std::size_t available_memory_bytes() {
  std::size_t available = proc_kib_field("/proc/meminfo", "MemAvailable:");
  if (available == 0) {
    const long pages = ::sysconf(_SC_AVPHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
    if (pages > 0 && size > 0)
      available = static_cast<std::size_t>(pages) * static_cast<std::size_t>(size);
  }
  // An address-space limit (ulimit -v) ends a process at its allocation however much memory the
  // machine has: what is left under it counts too.
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    const std::size_t used = proc_kib_field("/proc/self/status", "VmSize:");
    const std::size_t cap = static_cast<std::size_t>(limit.rlim_cur);
    const std::size_t left = cap > used ? cap - used : 1;
    available = available == 0 ? left : std::min(available, left);
  }
  return available;
}

MemoryNeed solve_memory_need(const Problem& problem, Layout layout,
                             const std::vector<Variant>& variants, const SolverOptions& options) {
  const std::size_t rows = problem.partition.size() * problem.actions.size();
  const MemoryEstimate compile = estimate_memory(problem, layout);
  // A stochastic model's disturbance nodes a row: its cell form is one a node, and its Jacobi
  // sweep holds one node's values beside the expectation (kernels/expected_stencil_view.hpp).
  const std::size_t nodes = noise_nodes(problem.model->noise()).count();
  // Per variant: the iterate, the result's theta, and the Jacobi spare or (serial, under a stop
  // request, which the command line and Python always give) the copy of a sweep's start.
  std::size_t thetas = 0, cells = 0;
  for (Variant v : variants) {
    thetas += 3 * rows * sizeof(double);
    const bool jacobi = sweep_of(v) == Sweep::jacobi;
    if (jacobi && nodes > 1) thetas += rows * sizeof(double);
    // The value order (fuzzyq/value_order.hpp) while it is built: the states' values and two
    // orders of 32-bit states (a block variant's regrouped one replaces the first).
    if (!jacobi && options.serial_order == SerialOrder::value)
      thetas += problem.partition.size() * (sizeof(double) + 2 * sizeof(std::int32_t));
    // The cell form, where the solve may take it (sweep_planner.hpp), one a disturbance node.
    if (jacobi && layout == Layout::stencil &&
        detail::may_sweep_cells(options.sweep_order, options.plan, options.max_iter)) {
      cells += std::max<std::size_t>(1, nodes) *
               kernels::CellTable::estimated_bytes(rows, problem.partition.dims());
    }
  }
  const std::size_t solving = compile.table_bytes + thetas + cells;
  MemoryNeed need;
  need.bytes = std::max(compile.peak_bytes, solving);
  need.detail = fmt::format(
      "compiling {:.2f} GiB (table {:.2f} GiB and the model's samples), solving {:.2f} GiB (the "
      "table, {:.2f} GiB of theta for {} variant{}{})",
      gib(compile.peak_bytes), gib(compile.table_bytes), gib(solving), gib(thetas), variants.size(),
      variants.size() == 1 ? "" : "s",
      cells > 0 ? fmt::format(", {:.2f} GiB of cell-order tables", gib(cells)) : std::string());
  return need;
}

MemoryNeed plan_memory_need(const Problem& problem, Layout layout, const SolvePlan& plan) {
  MemoryNeed need = solve_memory_need(problem, layout, plan.variants, plan.options);
  if (plan.warm_grid.empty()) return need;
  check_coarse_counts(problem, plan.warm_grid);
  const Problem coarse = with_uniform_grid(problem, plan.warm_grid);
  const std::vector<Variant> coarse_variants =
      plan.warm_variant ? std::vector<Variant>{*plan.warm_variant} : plan.variants;
  const MemoryNeed warm =
      solve_memory_need(coarse, auto_layout(coarse), coarse_variants, plan.options);
  need.bytes += warm.bytes;
  need.detail += fmt::format("; and the coarse grid's solve first, {:.2f} GiB ({})",
                             gib(warm.bytes), warm.detail);
  return need;
}

MemoryNeed evaluation_memory_need(std::size_t starts, std::size_t state_dim, std::size_t policies) {
  // Bytes per start: the start itself (a vector, with the allocator's 16), and per policy its
  // outcome, its JSON object (nlohmann's nodes), the JSON text dumped from it and its CSV line.
  // Checked against a run: 160,000 starts of the 4-D navigation with both policies peaked at
  // 608 MiB, against 721 MiB estimated.
  const std::size_t start_bytes = 40 + 8 * state_dim;
  const std::size_t outcome_bytes = 96 + 8 * state_dim;
  const std::size_t json_bytes = 1000 + 150 * state_dim + 300 + 40 * state_dim;
  const std::size_t csv_bytes = 40 + 25 * state_dim;
  const std::size_t per_start = start_bytes + policies * (outcome_bytes + json_bytes + csv_bytes);
  MemoryNeed need;
  need.bytes = starts > std::numeric_limits<std::size_t>::max() / per_start
                   ? std::numeric_limits<std::size_t>::max()
                   : starts * per_start;
  const std::string count = starts == std::numeric_limits<std::size_t>::max()
                                ? std::string("more than 1.8e19 (the grid's product overflows)")
                                : fmt::format("{}", starts);
  need.detail =
      fmt::format("{} starts x {} policies, about {} bytes per start", count, policies, per_start);
  return need;
}

}  // namespace fuzzyq

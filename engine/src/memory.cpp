// SPDX-License-Identifier: MIT
#include "fuzzyq/memory.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <algorithm>
#include <fstream>
#include <sstream>

namespace fuzzyq {

namespace {
double gib(std::size_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0 * 1024.0); }
}  // namespace

std::size_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemAvailable:", 0) == 0) {
      std::istringstream fields(line.substr(13));
      std::size_t kib = 0;
      if (fields >> kib) return kib * 1024;
    }
  }
  const long pages = ::sysconf(_SC_AVPHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && size > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(size)
                               : 0;
}

MemoryNeed solve_memory_need(const Problem& problem, Layout layout,
                             const std::vector<Variant>& variants, const SolverOptions& options) {
  const std::size_t rows = problem.partition.size() * problem.actions.size();
  const MemoryEstimate compile = estimate_memory(problem, layout);
  // Per variant: the iterate, the Jacobi spare (none for serial), the result's theta.
  std::size_t thetas = 0, cells = 0;
  for (Variant v : variants) {
    thetas += (is_serial(v) ? 2 : 3) * rows * sizeof(double);
    const bool jacobi = !is_serial(v) && !is_block(v);
    // The cell form, where the solve may take it (kernels/cell_table.hpp: about 52 bytes per row
    // at 4 dimensions; 8 per dimension, reward, row and action indices, flags).
    if (jacobi && layout == Layout::stencil && options.sweep_order != SweepOrder::rows) {
      cells += rows * (problem.partition.dims() * sizeof(double) + 2 * sizeof(double) + 4 + 1);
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

}  // namespace fuzzyq

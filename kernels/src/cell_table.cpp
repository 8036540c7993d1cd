// SPDX-License-Identifier: MIT
#include "fuzzyq/kernels/cell_table.hpp"

#include "fuzzyq/kernels/huge_pages.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace fuzzyq::kernels {

std::size_t CellTable::bytes() const noexcept {
  return (strides.size() + wrap_strides.size() + base.size() + first.size() + row.size()) *
             sizeof(std::int64_t) +
         (frac.size() + reward.size()) * sizeof(double) + action.size() * sizeof(std::int32_t) +
         wrap.size() + terminal.size();
}

std::size_t ExpectedCellTable::groups() const noexcept {
  std::size_t g = 0;
  for (const CellTable& n : nodes) g += n.groups();
  return g;
}
double ExpectedCellTable::rows_per_group() const noexcept {
  const std::size_t g = groups();
  return g == 0 ? 0.0 : static_cast<double>(rows() * samples()) / static_cast<double>(g);
}
std::size_t ExpectedCellTable::bytes() const noexcept {
  std::size_t b = probability.size() * sizeof(double);
  for (const CellTable& n : nodes) b += n.bytes();
  return b;
}

ExpectedCellTable build_cell_table(const ExpectedStencilView& t, std::size_t actions) {
  if (t.samples() == 0 || t.sub.rows() % t.samples() != 0) {
    throw std::invalid_argument("build_cell_table: " + std::to_string(t.sub.rows()) +
                                " sub-rows are not whole rows of " + std::to_string(t.samples()) +
                                " samples");
  }
  ExpectedCellTable c;
  c.probability.assign(t.probability.begin(), t.probability.end());
  c.nodes.reserve(t.samples());
  for (std::size_t s = 0; s < t.samples(); ++s)
    c.nodes.push_back(build_cell_table(t.node(s), actions));
  return c;
}

CellTable build_cell_table(const StencilView& t, std::size_t actions) {
  const std::size_t rows = t.rows();
  if (actions == 0 || rows % actions != 0) {
    throw std::invalid_argument("build_cell_table: " + std::to_string(rows) +
                                " rows are not a multiple of " + std::to_string(actions) +
                                " actions");
  }
  if (t.dims < 1 || t.dims > kMaxStencilDims) {
    throw std::invalid_argument("build_cell_table: dimension " + std::to_string(t.dims) +
                                " outside 1 to " + std::to_string(kMaxStencilDims));
  }
  const std::size_t states = rows / actions;
  const std::size_t d = t.dims;
  if (rows == 0) {
    CellTable empty;
    empty.dims = d;
    empty.actions = actions;
    empty.first = {0};
    return empty;
  }

  // Rows by base state (a counting sort, stable), then within a base by wrap mask.
  std::vector<std::size_t> start(states + 1, 0);
  for (std::size_t r = 0; r < rows; ++r) {
    const auto b = static_cast<std::size_t>(t.base[r]);
    if (b >= states) {
      throw std::invalid_argument("build_cell_table: row " + std::to_string(r) + " has base " +
                                  std::to_string(t.base[r]) + " outside its " +
                                  std::to_string(states) + " states");
    }
    ++start[b + 1];
  }
  for (std::size_t s = 0; s < states; ++s) start[s + 1] += start[s];
  if (actions > std::size_t{1} << 31) {
    throw std::invalid_argument("build_cell_table: " + std::to_string(actions) +
                                " actions do not fit the table's 32-bit action index");
  }

  CellTable c;
  c.dims = d;
  c.actions = actions;
  c.rows = rows;
  c.strides.assign(t.strides.begin(), t.strides.end());
  c.wrap_strides.assign(t.wrap_strides.begin(), t.wrap_strides.end());
  const std::size_t n = rows + CellTable::kPadding;
  resize_on_huge_pages(c.frac, d * n);
  resize_on_huge_pages(c.reward, n);
  resize_on_huge_pages(c.row, n);
  resize_on_huge_pages(c.action, n);
  if (!t.terminal.empty()) resize_on_huge_pages(c.terminal, n);
  // Row r of the stencil table at position p of the cell-major one.
  const auto place = [&](std::size_t p, std::size_t r) {
    for (std::size_t k = 0; k < d; ++k) c.frac[k * n + p] = t.frac[r * d + k];
    c.reward[p] = t.reward[r];
    c.row[p] = static_cast<std::int64_t>(r);
    c.action[p] = static_cast<std::int32_t>(r % actions);
    if (!c.terminal.empty()) c.terminal[p] = t.is_terminal(r) ? 1 : 0;
  };
  // Groups: each run of equal (base, wrap) in chunks of 8.
  if (t.wrap.empty()) {
    // Rows in row order, each written to its place (a stable counting sort by base): the reads
    // are sequential and only the writes scatter, several times faster than gathering the rows
    // in cell order. A base's rows are then one run. The rows go in contiguous chunks, one per
    // thread, side by side, chunk q's rows of a base after those of the chunks before it: the
    // placement of one pass in row order, in any arena. A chunk's counts take a state's worth of
    // memory, so there are at most as many chunks as rows per state.
    const auto arena = static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
    const std::size_t chunks = std::clamp<std::size_t>(std::min(arena, rows / states), 1, 64);
    const auto chunk_rows = [&](std::size_t q) {
      return std::pair{q * rows / chunks, (q + 1) * rows / chunks};
    };
    std::vector<std::vector<std::size_t>> next(chunks);
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t q) {
      next[q].assign(states, 0);
      const auto [lo, hi] = chunk_rows(q);
      for (std::size_t r = lo; r < hi; ++r) ++next[q][static_cast<std::size_t>(t.base[r])];
    });
    for (std::size_t b = 0; b < states; ++b) {
      std::size_t at = start[b];
      for (std::size_t q = 0; q < chunks; ++q) at += std::exchange(next[q][b], at);
    }
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t q) {
      const auto [lo, hi] = chunk_rows(q);
      for (std::size_t r = lo; r < hi; ++r)
        place(next[q][static_cast<std::size_t>(t.base[r])]++, r);
    });
    // The groups: counted first, so that their arrays are allocated once (1.3 million groups at
    // 41 x 41 x 21 x 21, whose growth by push_back cost 0.05 s of the build).
    std::size_t groups = 0;
    for (std::size_t s = 0; s < states; ++s) groups += (start[s + 1] - start[s] + 7) / 8;
    resize_on_huge_pages(c.base, groups);
    resize_on_huge_pages(c.first, groups + 1);
    std::size_t g = 0;
    for (std::size_t s = 0; s < states; ++s) {
      for (std::size_t k = start[s]; k < start[s + 1]; k += 8, ++g) {
        c.first[g] = static_cast<std::int64_t>(k);
        c.base[g] = static_cast<std::int64_t>(s);
      }
    }
    c.first[groups] = static_cast<std::int64_t>(rows);
  } else {
    std::vector<std::size_t> group_start;
    group_start.reserve(rows / 4 + 1);
    std::vector<std::size_t> order(rows);
    {
      std::vector<std::size_t> next(start.begin(), start.end() - 1);
      for (std::size_t r = 0; r < rows; ++r) order[next[static_cast<std::size_t>(t.base[r])]++] = r;
    }
    for (std::size_t s = 0; s < states; ++s) {
      std::stable_sort(order.begin() + static_cast<std::ptrdiff_t>(start[s]),
                       order.begin() + static_cast<std::ptrdiff_t>(start[s + 1]),
                       [&](std::size_t a, std::size_t b) { return t.wrap[a] < t.wrap[b]; });
    }
    for (std::size_t k = 0; k < rows;) {
      const std::size_t r = order[k];
      std::size_t end = k + 1;
      while (end < rows && end - k < 8 && t.base[order[end]] == t.base[r] &&
             t.wrap_mask(order[end]) == t.wrap_mask(r)) {
        ++end;
      }
      group_start.push_back(k);
      c.base.push_back(t.base[r]);
      c.wrap.push_back(t.wrap[r]);
      k = end;
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 16384),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t p = range.begin(); p != range.end(); ++p)
                          place(p, order[p]);
                      });
    group_start.push_back(rows);
    c.first.assign(group_start.begin(), group_start.end());
  }
  // The padding: copies of the last row, so that 8-lane loads stay inside the arrays.
  for (std::size_t p = rows; p < n; ++p) place(p, static_cast<std::size_t>(c.row[rows - 1]));
  return c;
}

}  // namespace fuzzyq::kernels

// SPDX-License-Identifier: MIT
#include "fuzzyq/value_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "fuzzyq/kernels/huge_pages.hpp"

namespace fuzzyq {

namespace {
// The blocks [first + q n, first + (q + 1) n) of [first, last) in decreasing order of their
// largest value, appended to `order`; with `sort_blocks`, each block's states in decreasing value
// (else in index order). Ties keep index order.
void by_largest(const std::vector<double>& value, std::size_t first, std::size_t last,
                std::size_t n, bool sort_blocks, std::vector<std::int32_t>& order) {
  const std::size_t count = (last - first + n - 1) / n;
  std::vector<double> largest(count);
  for (std::size_t q = 0; q < count; ++q) {
    const auto lo = value.begin() + static_cast<std::ptrdiff_t>(first + q * n);
    const auto hi =
        value.begin() + static_cast<std::ptrdiff_t>(std::min(last, first + (q + 1) * n));
    largest[q] = *std::max_element(lo, hi);
  }
  std::vector<std::size_t> block(count);
  std::iota(block.begin(), block.end(), std::size_t{0});
  std::stable_sort(block.begin(), block.end(),
                   [&](std::size_t a, std::size_t b) { return largest[a] > largest[b]; });
  for (const std::size_t q : block) {
    const std::size_t at = order.size();
    for (std::size_t i = first + q * n; i < std::min(last, first + (q + 1) * n); ++i)
      order.push_back(static_cast<std::int32_t>(i));
    if (sort_blocks) {
      std::stable_sort(order.begin() + static_cast<std::ptrdiff_t>(at), order.end(),
                       [&](std::int32_t a, std::int32_t b) { return value[a] > value[b]; });
    }
  }
}
}  // namespace

std::vector<std::int32_t> value_order(std::span<const double> theta, std::size_t states,
                                      std::size_t actions, ValueSlices slices) {
  if (!theta.empty() && theta.size() != states * actions) {
    throw std::invalid_argument("value_order: theta has " + std::to_string(theta.size()) +
                                " entries for " + std::to_string(states) + " states x " +
                                std::to_string(actions) + " actions");
  }
  if (slices.states == 0 || slices.run == 0 || slices.states % slices.run != 0) {
    throw std::invalid_argument("value_order: slices of " + std::to_string(slices.states) +
                                " states in runs of " + std::to_string(slices.run));
  }
  // Each of these holds one entry per state: on huge pages, as the solve's buffers (a page fault
  // costs more than the zero-fill on the VMs).
  std::vector<double> value;
  kernels::resize_on_huge_pages(value, states);
  if (!theta.empty()) {
    for (std::size_t i = 0; i < states; ++i) {
      const auto row = theta.subspan(i * actions, actions);
      value[i] = *std::max_element(row.begin(), row.end());
      // A NaN would break the sort's order (and the solve refuses such a start anyway).
      if (!std::isfinite(value[i])) {
        throw std::invalid_argument("value_order: state " + std::to_string(i) +
                                    " of the start has no finite value");
      }
    }
  }
  std::vector<std::int32_t> slice_order;
  slice_order.reserve(states);
  kernels::advise_huge_pages(slice_order.data(), states * sizeof(std::int32_t));
  by_largest(value, 0, states, slices.states, false, slice_order);
  std::vector<std::int32_t> order;
  order.reserve(states);
  kernels::advise_huge_pages(order.data(), states * sizeof(std::int32_t));
  for (std::size_t k = 0; k < states;) {
    // slice_order holds each slice's states consecutively, in index order
    const auto first = static_cast<std::size_t>(slice_order[k]);
    const std::size_t last = std::min(states, first + slices.states);
    by_largest(value, first, last, slices.run, true, order);
    k += last - first;
  }
  return order;
}

ValueSlices value_slices(const GridShape* shape, std::size_t states) {
  if (shape == nullptr || shape->states.empty()) return {std::max<std::size_t>(1, states), 1};
  const std::size_t run = std::max<std::size_t>(1, shape->states.back());
  std::size_t slice = run;
  for (std::size_t k = shape->states.size() - 1; k-- > 0;) {
    if (slice * shape->states[k] > kValueSliceStates) break;
    slice *= shape->states[k];
  }
  return {slice, run};
}

void check_visit_order(std::span<const std::int32_t> order, std::size_t states) {
  if (order.size() != states) {
    throw std::invalid_argument("a visit order of " + std::to_string(order.size()) +
                                " states for a table of " + std::to_string(states));
  }
  std::vector<bool> seen(states, false);
  for (const std::int32_t s : order) {
    const bool inside = s >= 0 && static_cast<std::size_t>(s) < states;
    if (!inside || seen[static_cast<std::size_t>(s)]) {
      throw std::invalid_argument("the visit order of " + std::to_string(states) +
                                  " states holds state " + std::to_string(s) +
                                  (inside ? " more than once" : ", outside them"));
    }
    seen[static_cast<std::size_t>(s)] = true;
  }
}

std::vector<std::int32_t> order_within_blocks(std::span<const std::int32_t> order,
                                              std::size_t blocks) {
  const std::size_t states = order.size();
  if (blocks == 0 || blocks > states) {
    throw std::invalid_argument("order_within_blocks: " + std::to_string(blocks) + " blocks for " +
                                std::to_string(states) + " states");
  }
  // next[b]: where block b's next state goes; block b starts at b N / blocks.
  std::vector<std::size_t> next(blocks);
  for (std::size_t b = 0; b < blocks; ++b) next[b] = b * states / blocks;
  std::vector<std::int32_t> out;
  kernels::resize_on_huge_pages(out, states);
  const auto not_a_permutation = [&](std::int32_t s) {
    return std::invalid_argument(
        "order_within_blocks: the order of " + std::to_string(states) + " states holds state " +
        std::to_string(s) +
        (s >= 0 && static_cast<std::size_t>(s) < states ? " more than once" : ", outside them"));
  };
  std::vector<bool> seen(states, false);
  for (const std::int32_t s : order) {
    if (s < 0 || static_cast<std::size_t>(s) >= states || seen[static_cast<std::size_t>(s)])
      throw not_a_permutation(s);
    seen[static_cast<std::size_t>(s)] = true;
    // The block of state s: the largest b with b N / blocks <= s.
    const auto i = static_cast<std::size_t>(s);
    std::size_t b = std::min(blocks - 1, i * blocks / states);
    while (b > 0 && b * states / blocks > i) --b;
    while (b + 1 < blocks && (b + 1) * states / blocks <= i) ++b;
    out[next[b]++] = s;  // a permutation fills each block exactly
  }
  return out;
}

}  // namespace fuzzyq

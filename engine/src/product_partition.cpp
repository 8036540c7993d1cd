// SPDX-License-Identifier: MIT
#include "fuzzyq/product_partition.hpp"

#include <fmt/format.h>
#include <cassert>
#include <limits>
#include <stdexcept>

namespace fuzzyq {

namespace {
constexpr std::size_t kMaxDims = 20;  // 2^20 corners per point is already far past useful
}  // namespace

std::size_t grid_state_count(std::span<const std::size_t> counts) noexcept {
  std::size_t total = 1;
  for (std::size_t c : counts) {
    if (c != 0 && total > std::numeric_limits<std::size_t>::max() / c)
      return std::numeric_limits<std::size_t>::max();
    total *= c;
  }
  return total;
}

ProductPartition::ProductPartition(std::vector<TriangularPartition> dims) : dims_(std::move(dims)) {
  if (dims_.empty()) throw std::invalid_argument("a product partition needs at least 1 dimension");
  if (dims_.size() > kMaxDims) {
    throw std::invalid_argument(fmt::format(
        "a product partition supports at most {} dimensions, got {}", kMaxDims, dims_.size()));
  }
  strides_.assign(dims_.size(), 1);
  for (std::size_t k = dims_.size(); k-- > 0;) {
    strides_[k] = size_;
    size_ *= dims_[k].size();
    if (size_ > kMaxStates) {
      throw std::invalid_argument(
          fmt::format("the product partition has more than {} sets", kMaxStates));
    }
  }
}

void ProductPartition::center(std::size_t i, std::span<double> out) const {
  assert(out.size() == dims_.size());
  for (std::size_t k = 0; k < dims_.size(); ++k) {
    out[k] = dims_[k].center((i / strides_[k]) % dims_[k].size());
  }
}

std::vector<double> ProductPartition::center(std::size_t i) const {
  std::vector<double> x(dims_.size());
  center(i, x);
  return x;
}

ProductPartition::Cell ProductPartition::cell(std::span<const double> x,
                                              std::span<double> frac) const {
  assert(x.size() == dims_.size() && frac.size() >= dims_.size());
  Cell c;
  for (std::size_t k = 0; k < dims_.size(); ++k) {
    const Bracket b = dims_[k].bracket(x[k]);
    c.base += b.lower * strides_[k];
    frac[k] = b.upper_weight;
    if (b.upper < b.lower) c.wrap |= 1U << k;
  }
  return c;
}

std::size_t ProductPartition::membership(std::span<const double> x, std::span<std::int32_t> index,
                                         std::span<double> degree) const {
  assert(x.size() == dims_.size());
  Bracket brackets[kMaxDims];
  for (std::size_t k = 0; k < dims_.size(); ++k) brackets[k] = dims_[k].bracket(x[k]);
  return membership(std::span<const Bracket>(brackets, dims_.size()), index, degree);
}

std::size_t ProductPartition::membership(std::span<const Bracket> brackets,
                                         std::span<std::int32_t> index,
                                         std::span<double> degree) const {
  assert(brackets.size() == dims_.size());
  assert(index.size() >= max_nonzeros() && degree.size() >= max_nonzeros());
  // Grow the list of corners one dimension at a time: each corner splits into its lower and upper
  // neighbour along dimension k. Zero factors are skipped, so a point on a center of every
  // dimension yields a single corner with degree exactly 1.
  std::size_t count = 1;
  index[0] = 0;
  degree[0] = 1.0;
  for (std::size_t k = 0; k < dims_.size(); ++k) {
    const Bracket& b = brackets[k];
    const auto lo = static_cast<std::int32_t>(b.lower * strides_[k]);
    const auto hi = static_cast<std::int32_t>(b.upper * strides_[k]);
    const double w_hi = b.upper_weight;
    const double w_lo = 1.0 - w_hi;
    std::size_t next = count;
    if (w_hi != 0.0) {
      for (std::size_t m = 0; m < count; ++m) {
        index[next] = index[m] + hi;
        degree[next] = degree[m] * w_hi;
        ++next;
      }
    }
    if (w_lo != 0.0) {
      for (std::size_t m = 0; m < count; ++m) {
        index[m] += lo;
        degree[m] *= w_lo;
      }
    } else {
      // Only the upper corners survive: move them down over the lower ones.
      for (std::size_t m = count; m < next; ++m) {
        index[m - count] = index[m];
        degree[m - count] = degree[m];
      }
      next -= count;
    }
    count = next;
  }
  return count;
}

}  // namespace fuzzyq

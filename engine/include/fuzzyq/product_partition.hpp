// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzzyq/partition.hpp"

namespace fuzzyq {

// The d-dimensional product of 1-D triangular partitions (the paper's eq. 13): one fuzzy set per
// combination (i_1, ..., i_d) of 1-D sets, with degree mu_{i_1}(x_1) * ... * mu_{i_d}(x_d).
// Sets are numbered lexicographically over (i_1, ..., i_d), the last dimension fastest; that is
// also the row order of theta.
// The states of a grid with counts[k] centers in dimension k (their product), or SIZE_MAX when the
// product overflows: for checking a grid's size before any of it is built.
[[nodiscard]] std::size_t grid_state_count(std::span<const std::size_t> counts) noexcept;

class ProductPartition {
 public:
  // Memberships are stored as 32-bit state indices (half the bytes of 64-bit ones in the hot
  // loop), so a partition has at most 2^31 - 1 sets.
  static constexpr std::size_t kMaxStates = 2147483647;

  explicit ProductPartition(std::vector<TriangularPartition> dims);

  [[nodiscard]] std::size_t dims() const noexcept { return dims_.size(); }
  [[nodiscard]] const TriangularPartition& dim(std::size_t k) const { return dims_[k]; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  // The most nonzero memberships any point can have: 2^d.
  [[nodiscard]] std::size_t max_nonzeros() const noexcept { return std::size_t{1} << dims_.size(); }
  // Distance in set index between neighbours along dimension k.
  [[nodiscard]] std::size_t stride(std::size_t k) const { return strides_[k]; }

  // The center x_i of set i, written to out (size d).
  void center(std::size_t i, std::span<double> out) const;
  [[nodiscard]] std::vector<double> center(std::size_t i) const;

  // The nonzero memberships of x in O(2^d + d log n): index[m], degree[m] for m < the returned
  // count, at most max_nonzeros(). Corners with an exact zero degree are dropped; the degrees sum
  // to 1 up to rounding. Coordinates outside a dimension's outer centers are clamped to them, or
  // wrapped in a periodic dimension.
  std::size_t membership(std::span<const double> x, std::span<std::int32_t> index,
                         std::span<double> degree) const;
  // The same from x's brackets, one per dimension (dim(k).bracket(x[k])): for callers that meet
  // the same coordinates many times (a grid's centers) and bracket each once.
  std::size_t membership(std::span<const Bracket> brackets, std::span<std::int32_t> index,
                         std::span<double> degree) const;

  // The grid cell holding x, as the stencil layout stores it (kernels/stencil_view.hpp): the index
  // of its lower corner, and per dimension the upper corner's 1-D degree, written to frac (size
  // d); bit k of `wrap` is set when the cell is the seam of periodic dimension k (its upper corner
  // is center 0 again).
  struct Cell {
    std::size_t base = 0;
    unsigned wrap = 0;
  };
  Cell cell(std::span<const double> x, std::span<double> frac) const;

 private:
  std::vector<TriangularPartition> dims_;
  std::vector<std::size_t> strides_;
  std::size_t size_ = 1;
};

}  // namespace fuzzyq

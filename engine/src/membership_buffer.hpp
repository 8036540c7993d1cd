// SPDX-License-Identifier: MIT
#pragma once

// Scratch for the at most 2^d memberships of one point, for code that evaluates points one at a
// time (policies, plots) rather than compiling them.
#include <cstdint>
#include <span>
#include <vector>

#include "fuzzyq/product_partition.hpp"

namespace fuzzyq::detail {

struct MembershipBuffer {
  explicit MembershipBuffer(const ProductPartition& p)
      : partition(p), index(p.max_nonzeros()), degree(p.max_nonzeros()) {}
  std::size_t evaluate(std::span<const double> x) { return partition.membership(x, index, degree); }

  const ProductPartition& partition;
  std::vector<std::int32_t> index;
  std::vector<double> degree;
};

}  // namespace fuzzyq::detail

// SPDX-License-Identifier: MIT
#include "fuzzyq/warm_start.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <stdexcept>

#include "fuzzyq/kernels/huge_pages.hpp"
#include "membership_buffer.hpp"

namespace fuzzyq {

std::vector<double> interpolate_theta(const Problem& from, std::span<const double> theta,
                                      const Problem& to) {
  return interpolate_theta(from, theta, to, 0, to.partition.size());
}

std::vector<double> interpolate_theta(const Problem& from, std::span<const double> theta,
                                      const Problem& to, std::size_t first, std::size_t count) {
  const std::size_t m = from.actions.size();
  if (from.partition.dims() != to.partition.dims()) {
    throw std::invalid_argument(
        fmt::format("a warm start needs the same state dimensions: {} and {}",
                    from.partition.dims(), to.partition.dims()));
  }
  if (from.actions.values() != to.actions.values()) {
    throw std::invalid_argument("a warm start needs the same actions in both problems");
  }
  if (theta.size() != from.partition.size() * m) {
    throw std::invalid_argument(fmt::format("the warm start's theta has {} entries, not {} x {}",
                                            theta.size(), from.partition.size(), m));
  }
  if (first > to.partition.size() || count > to.partition.size() - first) {
    throw std::invalid_argument(fmt::format("a warm start of states {} to {} of {}", first,
                                            first + count, to.partition.size()));
  }
  // The target's centers form a grid: bracket each coordinate of each dimension once, and build
  // a center's memberships from its coordinates' brackets (the same as from the center itself).
  const std::size_t d = to.partition.dims();
  std::vector<std::vector<Bracket>> brackets(d);
  for (std::size_t k = 0; k < d; ++k) {
    for (const double c : to.partition.dim(k).centers())
      brackets[k].push_back(from.partition.dim(k).bracket(c));
  }
  std::vector<double> out;
  kernels::resize_on_huge_pages(out, count * m);  // on the VMs a page fault costs more than this
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(first, first + count, 1024),
      [&](const tbb::blocked_range<std::size_t>& range) {
        detail::MembershipBuffer mu(from.partition);
        std::vector<Bracket> b(d);
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          for (std::size_t k = 0; k < d; ++k) {
            b[k] = brackets[k][(i / to.partition.stride(k)) % to.partition.dim(k).size()];
          }
          const std::size_t n = from.partition.membership(b, mu.index, mu.degree);
          for (std::size_t j = 0; j < m; ++j) {
            double q = 0.0;
            for (std::size_t k = 0; k < n; ++k) {
              q += mu.degree[k] * theta[static_cast<std::size_t>(mu.index[k]) * m + j];
            }
            out[(i - first) * m + j] = q;
          }
        }
      });
  return out;
}

}  // namespace fuzzyq

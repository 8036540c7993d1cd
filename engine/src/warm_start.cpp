// SPDX-License-Identifier: MIT
#include "fuzzyq/warm_start.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <stdexcept>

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
  std::vector<double> out(count * m);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(first, first + count, 1024),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      detail::MembershipBuffer mu(from.partition);
                      std::vector<double> x(to.partition.dims());
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        to.partition.center(i, x);
                        const std::size_t n = mu.evaluate(x);
                        for (std::size_t j = 0; j < m; ++j) {
                          double q = 0.0;
                          for (std::size_t k = 0; k < n; ++k) {
                            q +=
                                mu.degree[k] * theta[static_cast<std::size_t>(mu.index[k]) * m + j];
                          }
                          out[(i - first) * m + j] = q;
                        }
                      }
                    });
  return out;
}

}  // namespace fuzzyq

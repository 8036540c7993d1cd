// SPDX-License-Identifier: MIT
#include "fuzzyq/bellman_residual.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/warm_start.hpp"
#include "membership_buffer.hpp"
#include "thread_arena.hpp"

namespace fuzzyq {

std::vector<double> bellman_residual(const Problem& solved, std::span<const double> theta,
                                     const Problem& at, double gamma, int threads) {
  if (solved.model != at.model) {
    throw std::invalid_argument("a Bellman residual needs the model theta was solved for");
  }
  // F(theta) at the points; this also checks dimensions, actions and theta's size.
  std::vector<double> residual = interpolate_theta(solved, theta, at);
  CompileOptions c;
  c.threads = threads;
  const ModelSamples s = sample_model(at, c);
  const std::size_t m = s.actions, d = s.dims, nodes = s.samples;
  detail::run_with_threads(threads, [&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, residual.size(), 1024),
        [&](const tbb::blocked_range<std::size_t>& range) {
          detail::MembershipBuffer mu(solved.partition);
          // The backup of sub-row q: its reward and the discounted best of theta at its next state.
          const auto backup = [&](std::size_t q) {
            double future = 0.0;
            if (s.terminal[q] == 0) {
              const std::size_t n = mu.evaluate(std::span<const double>(s.next).subspan(q * d, d));
              future = -std::numeric_limits<double>::infinity();
              for (std::size_t j = 0; j < m; ++j) {
                double v = 0.0;
                for (std::size_t k = 0; k < n; ++k)
                  v += mu.degree[k] * theta[static_cast<std::size_t>(mu.index[k]) * m + j];
                future = std::max(future, v);
              }
            }
            return s.reward[q] + gamma * future;
          };
          for (std::size_t r = range.begin(); r != range.end(); ++r) {
            if (nodes == 1) {
              residual[r] = backup(r) - residual[r];
              continue;
            }
            // A stochastic model's: the expectation over the row's disturbance nodes.
            double expected = 0.0;
            for (std::size_t n = 0; n < nodes; ++n)
              expected += s.probability[n] * backup(n * residual.size() + r);
            residual[r] = expected - residual[r];
          }
        });
  });
  return residual;
}

}  // namespace fuzzyq

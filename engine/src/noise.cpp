// SPDX-License-Identifier: MIT
#include "fuzzyq/noise.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace fuzzyq {

std::string_view to_string(NoiseDistribution d) noexcept {
  switch (d) {
    case NoiseDistribution::normal:
      return "normal";
    case NoiseDistribution::uniform:
      return "uniform";
    case NoiseDistribution::discrete:
      return "discrete";
  }
  return "normal";
}

std::optional<NoiseDistribution> parse_noise_distribution(std::string_view text) noexcept {
  for (const auto d :
       {NoiseDistribution::normal, NoiseDistribution::uniform, NoiseDistribution::discrete}) {
    if (text == to_string(d)) return d;
  }
  return std::nullopt;
}

void validate(const Noise& n) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument(fmt::format("noise '{}': {}", n.name, what));
  };
  switch (n.distribution) {
    case NoiseDistribution::normal:
      if (!std::isfinite(n.mean)) fail(fmt::format("mean = {} is not a finite number", n.mean));
      if (!std::isfinite(n.std) || n.std < 0.0)
        fail(fmt::format("std = {} is not a finite number of at least 0", n.std));
      break;
    case NoiseDistribution::uniform:
      if (!std::isfinite(n.low) || !std::isfinite(n.high) || !(n.low <= n.high))
        fail(fmt::format("low = {} and high = {} are not finite with low <= high", n.low, n.high));
      break;
    case NoiseDistribution::discrete: {
      if (n.values.empty()) fail("a discrete distribution needs values");
      if (n.values.size() != n.probabilities.size()) {
        fail(fmt::format("{} values and {} probabilities: one probability per value",
                         n.values.size(), n.probabilities.size()));
      }
      for (std::size_t i = 0; i < n.values.size(); ++i) {
        if (!std::isfinite(n.values[i]))
          fail(fmt::format("values[{}] = {} is not a finite number", i, n.values[i]));
        if (!std::isfinite(n.probabilities[i]) || n.probabilities[i] < 0.0) {
          fail(fmt::format("probabilities[{}] = {} is not a number in [0, 1]", i,
                           n.probabilities[i]));
        }
      }
      const double sum = std::accumulate(n.probabilities.begin(), n.probabilities.end(), 0.0);
      if (!(std::abs(sum - 1.0) <= kProbabilitySumTolerance)) {
        fail(fmt::format("the probabilities [{}] sum to {:.17g}, not 1 within {:g}",
                         fmt::join(n.probabilities, ", "), sum, kProbabilitySumTolerance));
      }
      return;
    }
  }
  if (n.samples < 1 || n.samples > kMaxNoiseSamples)
    fail(fmt::format("samples = {} is outside 1 to {}", n.samples, kMaxNoiseSamples));
}

double nominal_value(const Noise& n) {
  switch (n.distribution) {
    case NoiseDistribution::normal:
      return n.mean;
    case NoiseDistribution::uniform:
      return 0.5 * (n.low + n.high);
    case NoiseDistribution::discrete: {
      double mean = 0.0;
      for (std::size_t i = 0; i < n.values.size(); ++i) mean += n.probabilities[i] * n.values[i];
      return mean;
    }
  }
  return 0.0;
}

namespace {

struct Rule {
  std::vector<double> x, p;
};

// Golub and Welsch: the nodes of an n-point Gauss rule are the eigenvalues of the symmetric
// tridiagonal Jacobi matrix of the weight's orthogonal polynomials (off-diagonal `beta(k)`, k = 1
// .. n - 1, zero diagonal for the symmetric weights here), and the weights the squared first
// components of the unit eigenvectors, for a weight of total mass 1. The nodes are then made
// exactly symmetric (x_i = -x_{n-1-i}, the middle one 0) and the weights summed to 1.
template <class Beta>
Rule gauss_rule(int n, const Beta& beta) {
  Rule r;
  if (n == 1) return {{0.0}, {1.0}};
  Eigen::VectorXd diag = Eigen::VectorXd::Zero(n), sub(n - 1);
  for (int k = 1; k < n; ++k) sub(k - 1) = beta(k);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver;
  solver.computeFromTridiagonal(diag, sub, Eigen::ComputeEigenvectors);
  const Eigen::VectorXd& x = solver.eigenvalues();
  const Eigen::MatrixXd& v = solver.eigenvectors();
  r.x.resize(n);
  r.p.resize(n);
  for (int i = 0; i < n; ++i) {
    const int j = n - 1 - i;
    r.x[i] = 0.5 * (x(i) - x(j));
    r.p[i] = 0.5 * (v(0, i) * v(0, i) + v(0, j) * v(0, j));
  }
  if (n % 2 == 1) r.x[n / 2] = 0.0;
  const double sum = std::accumulate(r.p.begin(), r.p.end(), 0.0);
  for (double& p : r.p) p /= sum;
  return r;
}

// One disturbance's nodes and probabilities.
Rule rule_of(const Noise& n) {
  switch (n.distribution) {
    case NoiseDistribution::normal: {
      if (n.std == 0.0) return {{n.mean}, {1.0}};
      // Hermite polynomials of the standard normal density: beta_k = sqrt(k).
      Rule r = gauss_rule(n.samples, [](int k) { return std::sqrt(static_cast<double>(k)); });
      for (double& x : r.x) x = n.mean + n.std * x;
      return r;
    }
    case NoiseDistribution::uniform: {
      if (n.low == n.high) return {{n.low}, {1.0}};
      // Legendre polynomials of the uniform density on [-1, 1]: beta_k = k / sqrt(4k^2 - 1).
      Rule r = gauss_rule(n.samples, [](int k) {
        const double kk = static_cast<double>(k);
        return kk / std::sqrt(4.0 * kk * kk - 1.0);
      });
      const double mid = 0.5 * (n.low + n.high), half = 0.5 * (n.high - n.low);
      for (double& x : r.x) x = mid + half * x;
      return r;
    }
    case NoiseDistribution::discrete: {
      Rule r;
      for (std::size_t i = 0; i < n.values.size(); ++i) {
        if (n.probabilities[i] == 0.0) continue;
        r.x.push_back(n.values[i]);
        r.p.push_back(n.probabilities[i]);
      }
      return r;
    }
  }
  return {};
}

}  // namespace

NoiseNodes noise_nodes(const std::vector<Noise>& noise) {
  NoiseNodes out;
  out.dims = noise.size();
  if (noise.empty()) return out;
  // Node s of the first k disturbances holds w[s * k .. s * k + k); each disturbance's nodes are
  // appended fastest.
  std::vector<double> w;
  std::vector<double> p{1.0};
  for (std::size_t k = 0; k < noise.size(); ++k) {
    validate(noise[k]);
    const Rule r = rule_of(noise[k]);
    std::vector<double> next_w, next_p;
    next_w.reserve(p.size() * r.x.size() * (k + 1));
    for (std::size_t s = 0; s < p.size(); ++s) {
      for (std::size_t i = 0; i < r.x.size(); ++i) {
        next_w.insert(next_w.end(), w.begin() + static_cast<std::ptrdiff_t>(s * k),
                      w.begin() + static_cast<std::ptrdiff_t>((s + 1) * k));
        next_w.push_back(r.x[i]);
        next_p.push_back(p[s] * r.p[i]);
      }
    }
    w = std::move(next_w);
    p = std::move(next_p);
  }
  out.w = std::move(w);
  out.probability = std::move(p);
  return out;
}

double draw_noise(const Noise& n, std::mt19937_64& random) {
  switch (n.distribution) {
    case NoiseDistribution::normal:
      return n.std == 0.0 ? n.mean : std::normal_distribution<double>(n.mean, n.std)(random);
    case NoiseDistribution::uniform:
      return n.low == n.high ? n.low
                             : std::uniform_real_distribution<double>(n.low, n.high)(random);
    case NoiseDistribution::discrete:
      return n.values[std::discrete_distribution<std::size_t>(n.probabilities.begin(),
                                                              n.probabilities.end())(random)];
  }
  return 0.0;
}

std::string describe(const Noise& n) {
  switch (n.distribution) {
    case NoiseDistribution::normal:
      return fmt::format("{} ~ normal(mean {}, std {}), {} nodes", n.name, n.mean, n.std,
                         n.std == 0.0 ? 1 : n.samples);
    case NoiseDistribution::uniform:
      return fmt::format("{} ~ uniform(low {}, high {}), {} nodes", n.name, n.low, n.high,
                         n.low == n.high ? 1 : n.samples);
    case NoiseDistribution::discrete:
      return fmt::format("{} ~ discrete(values [{}], probabilities [{}])", n.name,
                         fmt::join(n.values, ", "), fmt::join(n.probabilities, ", "));
  }
  return n.name;
}

}  // namespace fuzzyq

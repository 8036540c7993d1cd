// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace fuzzyq {

// A disturbance w of a stochastic model (the paper's footnote 4) and its distribution. The solver
// sees it through quadrature nodes (noise_nodes below); simulation and evaluation draw from the
// distribution itself (draw_noise).
enum class NoiseDistribution {
  normal,    // mean, std; Gauss-Hermite nodes
  uniform,   // low, high; Gauss-Legendre nodes
  discrete,  // values with probabilities: the values are the nodes
};

[[nodiscard]] std::string_view to_string(NoiseDistribution d) noexcept;
// "normal", "uniform" or "discrete"; empty otherwise.
[[nodiscard]] std::optional<NoiseDistribution> parse_noise_distribution(
    std::string_view text) noexcept;

// The most quadrature nodes one disturbance may have.
inline constexpr int kMaxNoiseSamples = 64;
// How far a discrete distribution's probabilities may sum from 1.
inline constexpr double kProbabilitySumTolerance = 1e-12;

struct Noise {
  std::string name;
  NoiseDistribution distribution = NoiseDistribution::normal;
  double mean = 0.0, std = 0.0;               // normal
  double low = 0.0, high = 0.0;               // uniform
  std::vector<double> values, probabilities;  // discrete
  int samples = 1;                            // nodes of a normal or uniform disturbance
};

// Throws std::invalid_argument naming the disturbance, the field and its value: a negative or
// non-finite std, low > high, samples outside 1..kMaxNoiseSamples, discrete values and
// probabilities of different lengths, a negative probability, or probabilities whose sum is not 1
// within kProbabilitySumTolerance.
void validate(const Noise& noise);

// The value a deterministic step of the model uses (the nominal one): the mean.
[[nodiscard]] double nominal_value(const Noise& noise);

// The product rule over several disturbances: node s is a sample w_s (one value per disturbance,
// the first disturbance slowest) with probability p_s. A normal disturbance of std 0, a uniform one
// of low = high and a discrete one of one value have one node, so a model whose disturbances are
// all such has one node of probability 1 (its deterministic table, bitwise). Discrete values of
// probability 0 are left out. The nodes of a normal or uniform disturbance are those of the
// Gauss-Hermite (probabilists') or Gauss-Legendre rule, exact for polynomials of degree 2n - 1,
// symmetric about the mean, their weights summing to 1.
struct NoiseNodes {
  std::size_t dims = 0;             // disturbances
  std::vector<double> w;            // count() x dims
  std::vector<double> probability;  // count() entries

  [[nodiscard]] std::size_t count() const noexcept { return probability.size(); }
};
[[nodiscard]] NoiseNodes noise_nodes(const std::vector<Noise>& noise);

// One draw from the distribution (not from its nodes).
[[nodiscard]] double draw_noise(const Noise& noise, std::mt19937_64& random);

// "w ~ normal(mean 0, std 0.1), 5 nodes": a line for logs, records and model definitions.
[[nodiscard]] std::string describe(const Noise& noise);

}  // namespace fuzzyq

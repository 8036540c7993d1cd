// SPDX-License-Identifier: MIT
#include "fuzzyq/linear_system.hpp"

#include <fmt/format.h>
#include <Eigen/Dense>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace fuzzyq {

void DiscreteLinearSystem::step(std::span<const double> x, std::span<const double> u,
                                std::span<double> next) const {
  assert(x.size() == n && u.size() == m && next.size() == n);
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0.0;
    for (std::size_t j = 0; j < n; ++j) s += a[i * n + j] * x[j];
    for (std::size_t j = 0; j < m; ++j) s += b[i * m + j] * u[j];
    next[i] = s;
  }
}

DiscreteLinearSystem zero_order_hold(std::span<const double> a, std::span<const double> b,
                                     std::size_t n, std::size_t m, double ts) {
  if (n == 0 || a.size() != n * n || b.size() != n * m) {
    throw std::invalid_argument(fmt::format(
        "zero_order_hold: A has {} entries and B {}, for n = {} states and m = {} inputs", a.size(),
        b.size(), n, m));
  }
  if (!(ts > 0.0) || !std::isfinite(ts)) {
    throw std::invalid_argument(fmt::format("zero_order_hold: sample time {} is not positive", ts));
  }
  for (double v : a) {
    if (!std::isfinite(v)) throw std::invalid_argument("zero_order_hold: A is not finite");
  }
  for (double v : b) {
    if (!std::isfinite(v)) throw std::invalid_argument("zero_order_hold: B is not finite");
  }
  const auto size = static_cast<Eigen::Index>(n + m);
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(size, size);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) block(Eigen::Index(i), Eigen::Index(j)) = a[i * n + j] * ts;
    for (std::size_t j = 0; j < m; ++j)
      block(Eigen::Index(i), Eigen::Index(n + j)) = b[i * m + j] * ts;
  }
  const Eigen::MatrixXd e = block.exp();
  DiscreteLinearSystem d{n, m, std::vector<double>(n * n), std::vector<double>(n * m)};
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) d.a[i * n + j] = e(Eigen::Index(i), Eigen::Index(j));
    for (std::size_t j = 0; j < m; ++j) d.b[i * m + j] = e(Eigen::Index(i), Eigen::Index(n + j));
  }
  return d;
}

}  // namespace fuzzyq

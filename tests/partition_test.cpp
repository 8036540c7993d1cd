// SPDX-License-Identifier: MIT
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "fuzzyq/partition.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/product_partition.hpp"

using Catch::Matchers::Contains;
using fuzzyq::ProductPartition;
using fuzzyq::TriangularPartition;

namespace {

// The triangular membership written from its definition, independent of bracket(): it rises from
// the left neighbour's center to 1 at c_i and falls to 0 at the right neighbour's; the outer sets
// stay at 1 beyond the outer centers (clamping).
double hat(const std::vector<double>& c, std::size_t i, double x) {
  x = std::clamp(x, c.front(), c.back());
  if (x == c[i]) return 1.0;
  if (i > 0 && x > c[i - 1] && x < c[i]) return (x - c[i - 1]) / (c[i] - c[i - 1]);
  if (i + 1 < c.size() && x > c[i] && x < c[i + 1]) return (c[i + 1] - x) / (c[i + 1] - c[i]);
  return 0.0;
}

std::vector<double> random_centers(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<double> c(n);
  for (double& v : c) v = u(rng);
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  return c;
}

ProductPartition random_product(std::mt19937_64& rng, std::size_t d) {
  std::uniform_int_distribution<std::size_t> n(2, 7);
  std::vector<TriangularPartition> dims;
  for (std::size_t k = 0; k < d; ++k) dims.emplace_back(random_centers(rng, n(rng)));
  return ProductPartition(std::move(dims));
}

std::vector<double> random_point(std::mt19937_64& rng, const ProductPartition& p, double margin) {
  std::vector<double> x(p.dims());
  for (std::size_t k = 0; k < p.dims(); ++k) {
    const auto& c = p.dim(k).centers();
    std::uniform_real_distribution<double> u(c.front() - margin, c.back() + margin);
    x[k] = u(rng);
  }
  return x;
}

// All N product memberships by brute force, eq. (13) literally.
std::vector<double> brute_force(const ProductPartition& p, const std::vector<double>& x) {
  std::vector<double> mu(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    double m = 1.0;
    for (std::size_t k = 0; k < p.dims(); ++k) {
      m *= hat(p.dim(k).centers(), (i / p.stride(k)) % p.dim(k).size(), x[k]);
    }
    mu[i] = m;
  }
  return mu;
}

}  // namespace

TEST_CASE("1-D degrees match the definition, sum to 1 and are 1 at the centers", "[partition]") {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const auto c = random_centers(rng, 2 + trial % 9);
    const TriangularPartition p(c);
    for (std::size_t i = 0; i < c.size(); ++i) {
      for (std::size_t k = 0; k < c.size(); ++k) CHECK(p.degree(k, c[i]) == (k == i ? 1.0 : 0.0));
    }
    std::uniform_real_distribution<double> u(c.front() - 3, c.back() + 3);
    for (int s = 0; s < 100; ++s) {
      const double x = u(rng);
      double sum = 0.0;
      for (std::size_t i = 0; i < c.size(); ++i) {
        CHECK(p.degree(i, x) == Approx(hat(c, i, x)).margin(1e-14));
        sum += p.degree(i, x);
      }
      CHECK(sum == Approx(1.0).margin(1e-15));
    }
  }
}

TEST_CASE("product memberships equal a brute-force evaluation of all N sets", "[partition]") {
  std::mt19937_64 rng(11);
  for (std::size_t d = 1; d <= 4; ++d) {
    for (int trial = 0; trial < 20; ++trial) {
      const ProductPartition p = random_product(rng, d);
      std::vector<std::int32_t> idx(p.max_nonzeros());
      std::vector<double> deg(p.max_nonzeros());
      for (int s = 0; s < 50; ++s) {
        const auto x = random_point(rng, p, 1.0);
        const std::size_t n = p.membership(x, idx, deg);
        REQUIRE(n <= p.max_nonzeros());
        std::vector<double> sparse(p.size(), 0.0);
        double sum = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
          CHECK(deg[k] > 0.0);                                     // exact zeros are dropped
          CHECK(sparse[static_cast<std::size_t>(idx[k])] == 0.0);  // each set at most once
          sparse[static_cast<std::size_t>(idx[k])] = deg[k];
          sum += deg[k];
        }
        CHECK(sum == Approx(1.0).margin(1e-14));
        const auto dense = brute_force(p, x);
        for (std::size_t i = 0; i < p.size(); ++i)
          CHECK(sparse[i] == Approx(dense[i]).margin(1e-14));
      }
    }
  }
}

TEST_CASE("a center belongs to its own set with degree exactly 1", "[partition]") {
  const fuzzyq::Problem nav = fuzzyq::navigation_uniform_problem();
  const ProductPartition& p = nav.partition;
  std::vector<std::int32_t> idx(p.max_nonzeros());
  std::vector<double> deg(p.max_nonzeros());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto x = p.center(i);
    REQUIRE(p.membership(x, idx, deg) == 1);
    CHECK(idx[0] == static_cast<std::int32_t>(i));
    CHECK(deg[0] == 1.0);
  }
}

TEST_CASE("points outside the outer centers are clamped to them", "[partition]") {
  std::mt19937_64 rng(3);
  const ProductPartition p = random_product(rng, 3);
  std::vector<std::int32_t> i1(8), i2(8);
  std::vector<double> d1(8), d2(8);
  for (int s = 0; s < 200; ++s) {
    auto x = random_point(rng, p, 5.0);
    auto clamped = x;
    for (std::size_t k = 0; k < 3; ++k) {
      clamped[k] = std::clamp(x[k], p.dim(k).centers().front(), p.dim(k).centers().back());
    }
    const std::size_t n1 = p.membership(x, i1, d1);
    const std::size_t n2 = p.membership(clamped, i2, d2);
    REQUIRE(n1 == n2);
    for (std::size_t k = 0; k < n1; ++k) {
      CHECK(i1[k] == i2[k]);
      CHECK(d1[k] == d2[k]);
    }
  }
}

TEST_CASE("affine functions are reproduced exactly inside the grid", "[partition]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> coef(-3.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    const ProductPartition p = random_product(rng, 4);
    std::vector<double> a(4);
    for (double& v : a) v = coef(rng);
    const double b = coef(rng);
    const auto g = [&](const std::vector<double>& x) {
      double s = b;
      for (std::size_t k = 0; k < 4; ++k) s += a[k] * x[k];
      return s;
    };
    std::vector<std::int32_t> idx(p.max_nonzeros());
    std::vector<double> deg(p.max_nonzeros());
    for (int s = 0; s < 50; ++s) {
      const auto x = random_point(rng, p, 0.0);
      const std::size_t n = p.membership(x, idx, deg);
      double interp = 0.0;
      for (std::size_t k = 0; k < n; ++k)
        interp += deg[k] * g(p.center(static_cast<std::size_t>(idx[k])));
      CHECK(interp == Approx(g(x)).margin(1e-11));
    }
  }
}

TEST_CASE("bad centers are refused with the offending value", "[partition]") {
  CHECK_THROWS_WITH(TriangularPartition({1.0}), Contains("at least 2 centers, got 1"));
  CHECK_THROWS_WITH(TriangularPartition({0.0, 2.0, 1.0}),
                    Contains("center 2 = 1 follows center 1 = 2"));
  CHECK_THROWS_WITH(TriangularPartition({0.0, 0.0}), Contains("strictly increasing"));
  CHECK_THROWS_WITH(TriangularPartition({0.0, NAN}), Contains("center 1 is not finite"));
  CHECK_THROWS_WITH(TriangularPartition::uniform(1.0, 1.0, 3),
                    Contains("linspace needs finite a < b, got a = 1, b = 1"));
}

TEST_CASE("uniform partitions hit both bounds exactly", "[partition]") {
  const auto p = TriangularPartition::uniform(-5.0, 5.0, 41);
  CHECK(p.size() == 41);
  CHECK(p.centers().front() == -5.0);
  CHECK(p.centers().back() == 5.0);
  CHECK(p.center(20) == Approx(0.0).margin(1e-15));
}

TEST_CASE("linspace builds from both ends as MATLAB and Octave do", "[partition]") {
  for (std::size_t n : {2, 3, 10, 11, 21, 41}) {
    const auto c = fuzzyq::linspace(-3.141592653589793, 3.141592653589793, n);
    REQUIRE(c.size() == n);
    CHECK(c.front() == -3.141592653589793);
    CHECK(c.back() == 3.141592653589793);
    const double d = (c.back() - c.front()) / static_cast<double>(n - 1);
    for (std::size_t i = 0; i < n; ++i) {
      CHECK(c[i] == -c[n - 1 - i]);  // symmetric to the bit when a = -b
      if (i > 0 && i < n / 2) CHECK(c[i] == c.front() + static_cast<double>(i) * d);
      if (i > (n - 1) / 2 && i + 1 < n)
        CHECK(c[i] == c.back() - static_cast<double>(n - 1 - i) * d);
    }
    if (n % 2 == 1) CHECK(c[n / 2] == 0.0);
  }
  // The toolbox's 11 centers of the DC motor's angle: i * pi / 5 from the nearer end.
  const auto dc = fuzzyq::linspace(-3.141592653589793, 3.141592653589793, 11);
  CHECK(dc[1] == -3.141592653589793 + 0.6283185307179586);
  CHECK(dc[9] == 3.141592653589793 - 0.6283185307179586);
  // a + i (b - a) / (n - 1) differs from it in the last digits, which is why it is not used.
  const auto naive = [](double a, double b, std::size_t i, std::size_t n) {
    return a + static_cast<double>(i) * (b - a) / static_cast<double>(n - 1);
  };
  bool any_differs = false;
  const auto v = fuzzyq::linspace(-1.0, 2.0, 41);
  for (std::size_t i = 0; i < 41; ++i) any_differs = any_differs || v[i] != naive(-1.0, 2.0, i, 41);
  CHECK(any_differs);
  CHECK_THROWS_WITH(fuzzyq::linspace(0.0, 1.0, 1), Contains("n >= 2"));
}

TEST_CASE("the symmetric logarithmic grid is the toolbox's symloggrid", "[partition]") {
  const auto c = fuzzyq::symmetric_log_grid(7, 2.0);
  REQUIRE(c.size() == 7);
  // ls = (10^linspace(0, 1, 4) - 1) / 9, mirrored: 0, (10^(1/3) - 1) / 9 b, (10^(2/3) - 1) / 9 b,
  // b.
  CHECK(c[3] == 0.0);
  CHECK(c[6] == 2.0);
  CHECK(c[0] == -2.0);
  CHECK(c[4] == Approx(2.0 * (std::pow(10.0, 1.0 / 3) - 1) / 9).epsilon(1e-15));
  CHECK(c[5] == Approx(2.0 * (std::pow(10.0, 2.0 / 3) - 1) / 9).epsilon(1e-15));
  for (std::size_t i = 0; i < 7; ++i) CHECK(c[i] == -c[6 - i]);
  for (std::size_t i = 4; i < 6; ++i) CHECK(c[i + 1] - c[i] > c[i] - c[i - 1]);  // dense near 0
  CHECK_THROWS_WITH(fuzzyq::symmetric_log_grid(6, 1.0), Contains("odd number"));
}

TEST_CASE("a periodic partition: degrees sum to 1, continuous across the seam, periodic",
          "[partition][periodic]") {
  const double pi = 3.141592653589793;
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 30; ++trial) {
    // Centers on [-pi, pi): the toolbox's spacing, or random ones.
    std::vector<double> c;
    if (trial == 0) {
      c = fuzzyq::linspace(-pi, pi, 21);
      c.pop_back();
    } else {
      std::uniform_real_distribution<double> u(-pi, pi);
      for (int i = 0; i < 2 + trial % 7; ++i) c.push_back(u(rng));
      std::sort(c.begin(), c.end());
      c.erase(std::unique(c.begin(), c.end()), c.end());
      if (c.size() < 2) continue;
    }
    const auto p = TriangularPartition::periodic(c, 2 * pi);
    const std::size_t n = c.size();
    const auto degrees = [&](double x) {
      std::vector<double> d(n);
      for (std::size_t i = 0; i < n; ++i) d[i] = p.degree(i, x);
      return d;
    };
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < n; ++k) CHECK(p.degree(k, c[i]) == (k == i ? 1.0 : 0.0));
    }
    std::uniform_real_distribution<double> anywhere(-4 * pi, 4 * pi);
    for (int s = 0; s < 200; ++s) {
      const double x = anywhere(rng);
      const auto d = degrees(x);
      double sum = 0.0;
      for (double v : d) {
        CHECK(v >= 0.0);
        sum += v;
      }
      CHECK(sum == Approx(1.0).margin(1e-15));
      // One period on, the same degrees, up to the rounding of x + 2 pi itself.
      const auto e = degrees(x + 2 * pi);
      for (std::size_t i = 0; i < n; ++i) CHECK(e[i] == Approx(d[i]).margin(1e-12));
    }
    // Across the seam: just below c_0 + P the first set is nearly 1 and the last nearly 0, as
    // just above c_0; the seam cell interpolates linearly between the last and the first center.
    const double seam = c.front() + 2 * pi;
    double gap = seam - c.back();
    for (std::size_t i = 1; i < n; ++i) gap = std::min(gap, c[i] - c[i - 1]);
    const double eps = 1e-10;  // the degrees move by at most eps / gap either side
    const auto below = degrees(seam - eps);
    const auto above = degrees(c.front() + eps);
    for (std::size_t i = 0; i < n; ++i)
      CHECK(below[i] == Approx(above[i]).margin(2 * eps / gap + 1e-12));
    CHECK(below[0] == Approx(1.0).margin(eps / gap + 1e-12));
    const double mid = 0.5 * (c.back() + seam);
    CHECK(p.degree(n - 1, mid) == Approx(0.5).margin(1e-12));
    CHECK(p.degree(0, mid) == Approx(0.5).margin(1e-12));
  }
  CHECK_THROWS_WITH(TriangularPartition::periodic({-pi, 0.0, pi}, 2 * pi),
                    Contains("the seam is one center"));
  CHECK_THROWS_WITH(TriangularPartition::periodic({0.0, 1.0}, 0.0), Contains("positive, finite"));
}

TEST_CASE("product memberships on a periodic dimension are its seam's corners",
          "[partition][periodic]") {
  const double pi = 3.141592653589793;
  std::vector<double> angle = fuzzyq::linspace(-pi, pi, 9);
  angle.pop_back();
  const ProductPartition p(
      {TriangularPartition::periodic(angle, 2 * pi), TriangularPartition({-1.0, 0.0, 1.0})});
  std::vector<std::int32_t> idx(4);
  std::vector<double> deg(4);
  // Halfway between the last angle center (index 7) and pi = -pi (index 0), at velocity 0.5.
  const double x[2] = {0.5 * (angle.back() + pi), 0.5};
  REQUIRE(p.membership(x, idx, deg) == 4);
  std::vector<std::pair<std::int32_t, double>> got;
  for (std::size_t k = 0; k < 4; ++k) got.emplace_back(idx[k], deg[k]);
  std::sort(got.begin(), got.end());
  // States (angle i, velocity j) are i * 3 + j: (0, 1), (0, 2), (7, 1), (7, 2), 0.25 each.
  CHECK(got ==
        std::vector<std::pair<std::int32_t, double>>{{1, 0.25}, {2, 0.25}, {22, 0.25}, {23, 0.25}});
}

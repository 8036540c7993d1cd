// SPDX-License-Identifier: MIT
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "fuzzyq/consistency_study.hpp"
#include "fuzzyq/problems/problem_file.hpp"

using Catch::Matchers::Contains;

TEST_CASE("the log-log slope is the exponent of a power law", "[study]") {
  const std::vector<double> h = {0.5, 0.25, 0.125, 0.0625};
  std::vector<double> e;
  for (double x : h) e.push_back(3.0 * x * x);
  CHECK(fuzzyq::log_log_slope(h, e) == Approx(2.0).epsilon(1e-12));
  // Zeros carry no rate; fewer than two points give none.
  CHECK(std::isnan(fuzzyq::log_log_slope({0.5, 0.25}, {0.0, 1.0})));
}

TEST_CASE("the DC motor's Q error shrinks as the centres densify, within the paper's bound",
          "[study]") {
  const auto def = fuzzyq::builtin_definition("dc-motor");
  fuzzyq::ConsistencyOptions o;
  o.grids = {5, 9, 17};
  o.reference = 65;
  o.eval_points = 21;
  o.starts = 3;
  o.threads = 2;
  const fuzzyq::ConsistencyStudy s = fuzzyq::study_consistency(def.problem, def.options, o);
  REQUIRE(s.grids.size() == 3);
  CHECK(s.reference_coarse == 33);
  for (std::size_t k = 0; k < s.grids.size(); ++k) {
    const auto& g = s.grids[k];
    CHECK(g.centers == o.grids[k]);
    CHECK(g.sweeps > 0);
    // Proposition 4 with eps from Q_ref: the measured error is within 2 eps / (1 - gamma), up to
    // the reference's own error.
    CHECK(g.q_error_max <= g.a_priori_bound + 2 * s.reference_error);
    CHECK(g.q_error_mean <= g.q_error_max);
    // The per-action errors make up the whole: their largest is the max, their mean the mean.
    REQUIRE(g.q_error_max_per_action.size() == def.problem.actions.size());
    double largest = 0.0, mean = 0.0;
    for (std::size_t j = 0; j < g.q_error_max_per_action.size(); ++j) {
      largest = std::max(largest, g.q_error_max_per_action[j]);
      mean += g.q_error_mean_per_action[j] / double(g.q_error_mean_per_action.size());
    }
    CHECK(largest == g.q_error_max);
    CHECK(mean == Approx(g.q_error_mean).epsilon(1e-12));
    if (k > 0) {
      CHECK(g.spacing == Approx(s.grids[k - 1].spacing / 2));
      CHECK(g.q_error_max < s.grids[k - 1].q_error_max);
    }
  }
  // The reference is well below the errors it measures.
  CHECK(s.reference_error < s.grids.back().q_error_max);
  CHECK(s.rate_q_max > 0.5);
}

TEST_CASE("a study of grids out of order or a reference too coarse is refused", "[study]") {
  const auto def = fuzzyq::builtin_definition("dc-motor");
  fuzzyq::ConsistencyOptions o;
  o.grids = {9, 5};
  o.reference = 65;
  CHECK_THROWS_WITH(fuzzyq::study_consistency(def.problem, def.options, o),
                    Contains("grids must be increasing"));
  o.grids = {5, 9};
  o.reference = 17;
  CHECK_THROWS_WITH(fuzzyq::study_consistency(def.problem, def.options, o),
                    Contains("reference = 17"));
  o.grids = {5};
  CHECK_THROWS_WITH(fuzzyq::study_consistency(def.problem, def.options, o),
                    Contains("at least 2 grids"));
}

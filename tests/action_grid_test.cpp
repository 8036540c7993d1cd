// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include "fuzzyq/action_grid.hpp"

TEST_CASE("actions are numbered lexicographically, the last dimension fastest", "[actions]") {
  const fuzzyq::ActionGrid g({{-1, 0, 1}, {-1, 0, 1}});
  REQUIRE(g.size() == 9);
  CHECK(g.action(0) == std::vector<double>{-1, -1});
  CHECK(g.action(1) == std::vector<double>{-1, 0});
  CHECK(g.action(3) == std::vector<double>{0, -1});
  CHECK(g.action(4) == std::vector<double>{0, 0});
  CHECK(g.action(8) == std::vector<double>{1, 1});
}

TEST_CASE("bad action values are refused", "[actions]") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(fuzzyq::ActionGrid({{1, 1}}), Contains("lists the value 1 twice"));
  CHECK_THROWS_WITH(fuzzyq::ActionGrid(std::vector<std::vector<double>>{std::vector<double>{}}),
                    Contains("dimension 0 has no values"));
}

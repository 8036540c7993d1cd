// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include "cli_parse.hpp"

using Catch::Matchers::Contains;
using fuzzyq::cli::parse_numbers;

TEST_CASE("comma-separated numbers parse, and bad ones are named", "[cli]") {
  CHECK(parse_numbers("1,-2.5,0,3e-1", "--x0", 4) == std::vector<double>{1, -2.5, 0, 0.3});
  CHECK_THROWS_WITH(parse_numbers("1,x,0,0", "--x0", 4), Contains("component 2 ('x')"));
  CHECK_THROWS_WITH(parse_numbers("1,2,3", "--x0", 4), Contains("'1,2,3' has 3 components; 4"));
  CHECK_THROWS_WITH(parse_numbers("1,,3,4", "--x0", 4), Contains("component 2 ('')"));
  CHECK_THROWS_WITH(parse_numbers("1,2,3,inf", "--x0", 4), Contains("not a finite number"));
}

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

TEST_CASE("sizes parse with binary suffixes; nothing below one byte", "[cli]") {
  using fuzzyq::cli::parse_bytes;
  CHECK(parse_bytes("8G", "--max-memory") == std::size_t{8} << 30);
  CHECK(parse_bytes("512M", "--max-memory") == std::size_t{512} << 20);
  CHECK(parse_bytes("1.5K", "--max-memory") == 1536);
  CHECK(parse_bytes("100", "--max-memory") == 100);
  // Found by fuzz_cli_parse: ".3" was 0 bytes.
  for (const char* bad : {".3", "0", "-1G", "12Q", "G", "", "nan", "inf", "1e30"}) {
    INFO(bad);
    CHECK_THROWS_WITH(parse_bytes(bad, "--max-memory"), Catch::Contains("is not a size"));
  }
}

TEST_CASE("a value the library refused is named by the flag that gave it", "[cli]") {
  using fuzzyq::cli::throw_for_flag;
  using fuzzyq::cli::UsageError;
  const fuzzyq::cli::OptionFlags flags = {{"gamma", "--gamma"}, {"max_iter", "--max-iter"}};
  CHECK_THROWS_WITH(throw_for_flag(std::invalid_argument("gamma = 1.5 is outside [0, 1)"), flags),
                    "--gamma: gamma = 1.5 is outside [0, 1)");
  CHECK_THROWS_WITH(throw_for_flag(std::invalid_argument("max_iter: 0 is below 1"), flags),
                    "--max-iter: max_iter: 0 is below 1");
  // Another option's message, or a name that only begins like one, passes as it is.
  CHECK_THROWS_WITH(throw_for_flag(std::invalid_argument("gammas = 2"), flags), "gammas = 2");
  CHECK_THROWS_AS(throw_for_flag(std::invalid_argument("delta = 0"), flags), UsageError);
}

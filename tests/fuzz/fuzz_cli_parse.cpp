// SPDX-License-Identifier: MIT
// libFuzzer target: the command line's value parsers (lists of numbers, grid counts, sizes), on
// any text. Each must return a value that satisfies its contract or throw a UsageError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "cli_parse.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  using fuzzyq::cli::UsageError;
  try {
    for (double v : fuzzyq::cli::parse_numbers(text, "--x0")) {
      if (!std::isfinite(v)) __builtin_trap();
    }
  } catch (const UsageError&) {
  }
  try {
    for (std::size_t n : fuzzyq::cli::parse_counts(text, "--grid", 0, 2)) {
      if (n < 2) __builtin_trap();
    }
  } catch (const UsageError&) {
  }
  try {
    if (fuzzyq::cli::parse_bytes(text, "--max-memory") == 0) __builtin_trap();
  } catch (const UsageError&) {
  }
  return 0;
}

// SPDX-License-Identifier: MIT
#include "cli_parse.hpp"

#include <fmt/format.h>
#include <charconv>
#include <cmath>

namespace fuzzyq::cli {

std::vector<double> parse_numbers(const std::string& text, const std::string& flag,
                                  std::size_t expected) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size() ||
        !std::isfinite(v)) {
      throw UsageError(fmt::format("{} '{}': component {} ('{}') is not a finite number", flag,
                                   text, values.size() + 1, item));
    }
    values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (expected != 0 && values.size() != expected) {
    throw UsageError(fmt::format("{} '{}' has {} components; {} are needed", flag, text,
                                 values.size(), expected));
  }
  return values;
}

std::vector<std::size_t> parse_counts(const std::string& text, const std::string& flag,
                                      std::size_t expected, std::size_t minimum) {
  std::vector<std::size_t> counts;
  std::size_t k = 0;
  for (double v : parse_numbers(text, flag, expected)) {
    ++k;
    if (v != std::floor(v) || v < static_cast<double>(minimum) || v > 1e9) {
      throw UsageError(fmt::format("{} '{}': component {} ({}) must be a whole number >= {}", flag,
                                   text, k, v, minimum));
    }
    counts.push_back(static_cast<std::size_t>(v));
  }
  return counts;
}

}  // namespace fuzzyq::cli

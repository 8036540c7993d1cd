// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace fuzzyq::cli {

// A bad command-line value: main() prints it and exits with status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "1,-2.5,0,0" -> {1, -2.5, 0, 0}; with expected > 0 the count must match. Errors name the flag,
// the text and the offending component.
[[nodiscard]] std::vector<double> parse_numbers(const std::string& text, const std::string& flag,
                                                std::size_t expected = 0);

// "41,41,21,21" -> {41, 41, 21, 21}: whole numbers >= minimum, `expected` of them when > 0.
[[nodiscard]] std::vector<std::size_t> parse_counts(const std::string& text,
                                                    const std::string& flag, std::size_t expected,
                                                    std::size_t minimum);

}  // namespace fuzzyq::cli

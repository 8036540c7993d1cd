// SPDX-License-Identifier: MIT
#pragma once

// A choice's values and their names, each written once in a table of records (as HiGHS keeps its
// options): the parser, the printer, the messages that list the known names and the help texts
// of the command line and Python (fuzzyq/solve_option_table.hpp) all read the table.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace fuzzyq {

template <class E>
struct NamedValue {
  E value;
  std::string_view name;  // as the command line, Python, results.json and checkpoints spell it
  std::string_view help;  // what it means, for --help and docstrings
};

// The name of `value` in `table` ("unknown" when it has none: not reached for a whole table).
template <class E, std::size_t N>
[[nodiscard]] constexpr std::string_view name_in(const std::array<NamedValue<E>, N>& table,
                                                 E value) noexcept {
  for (const auto& v : table) {
    if (v.value == value) return v.name;
  }
  return "unknown";
}

// The value named `text`, if any.
template <class E, std::size_t N>
[[nodiscard]] constexpr std::optional<E> value_named(const std::array<NamedValue<E>, N>& table,
                                                     std::string_view text) noexcept {
  for (const auto& v : table) {
    if (v.name == text) return v.value;
  }
  return std::nullopt;
}

// "a, b, c": the names, for messages that list the known ones.
template <class E, std::size_t N>
[[nodiscard]] std::string names_in(const std::array<NamedValue<E>, N>& table) {
  std::string out;
  for (const auto& v : table) {
    if (!out.empty()) out += ", ";
    out += v.name;
  }
  return out;
}

// "a (help a), b (help b) or c (help c)": the names with their meanings, for help texts.
template <class E, std::size_t N>
[[nodiscard]] std::string described(const std::array<NamedValue<E>, N>& table) {
  std::string out;
  for (std::size_t k = 0; k < N; ++k) {
    if (k > 0) out += k + 1 == N ? " or " : ", ";
    out += table[k].name;
    if (!table[k].help.empty()) out += " (" + std::string(table[k].help) + ")";
  }
  return out;
}

}  // namespace fuzzyq

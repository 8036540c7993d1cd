// SPDX-License-Identifier: MIT
#include "fuzzyq/variant.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace fuzzyq {

namespace {
// The enumeration's order is the table's, so that spec_of() is an index.
constexpr bool table_in_order() {
  for (std::size_t k = 0; k < kVariants.size(); ++k) {
    if (static_cast<std::size_t>(kVariants[k].variant) != k) return false;
  }
  return true;
}
static_assert(table_in_order());
}  // namespace

std::string variant_names() {
  std::string out;
  for (const VariantSpec& s : kVariants) {
    if (!out.empty()) out += ", ";
    out += s.name;
  }
  return out;
}

Variant parse_variant(std::string_view text) {
  for (const VariantSpec& s : kVariants) {
    if (text == s.name) return s.variant;
  }
  throw std::invalid_argument(
      fmt::format("unknown variant '{}' (known: {})", text, variant_names()));
}

std::vector<Variant> parse_variants(std::string_view text) {
  if (text == "both") return {Variant::parallel, Variant::serial};
  std::vector<Variant> out;
  if (text == "all") {
    for (const VariantSpec& s : kVariants) out.push_back(s.variant);
    return out;
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item =
        text.substr(start, comma == std::string_view::npos ? comma : comma - start);
    Variant v{};
    try {
      v = parse_variant(item);
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument(
          fmt::format("'{}': '{}' is not one of {} (or both, all)", text, item, variant_names()));
    }
    if (std::find(out.begin(), out.end(), v) != out.end())
      throw std::invalid_argument(fmt::format("'{}' names {} twice", text, item));
    out.push_back(v);
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

std::string variants_text(const std::vector<Variant>& variants) {
  std::string out;
  for (Variant v : variants) {
    if (!out.empty()) out += ',';
    out += to_string(v);
  }
  return out;
}

}  // namespace fuzzyq

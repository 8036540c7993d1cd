// SPDX-License-Identifier: MIT
#include "fuzzyq/compiled_model.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <functional>
#include <numeric>
#include <stdexcept>

namespace fuzzyq {

static_assert(
    std::variant_size_v<CompiledModel::Table> == 4 &&
        std::is_same_v<std::variant_alternative_t<static_cast<std::size_t>(Layout::stencil),
                                                  CompiledModel::Table>,
                       StencilTable>,
    "Layout values index the Table alternatives");

std::string_view to_string(Layout layout) noexcept { return name_in(kLayouts, layout); }

Layout parse_layout(std::string_view text) {
  if (const auto v = value_named(kLayouts, text)) return *v;
  throw std::invalid_argument(
      fmt::format("unknown layout '{}' (known: {})", text, names_in(kLayouts)));
}

CompiledModel::CompiledModel(Table table, GridShape shape)
    : table_(std::move(table)), shape_(std::move(shape)) {
  if (shape_.states.empty()) shape_.states = {states()};
  if (shape_.actions.empty()) shape_.actions = {actions()};
  const auto product = [](const std::vector<std::size_t>& v) {
    return std::accumulate(v.begin(), v.end(), std::size_t{1}, std::multiplies<>());
  };
  if (product(shape_.states) != states() || product(shape_.actions) != actions()) {
    throw std::invalid_argument(fmt::format(
        "grid shape ({}) x ({}) does not match a table of {} states x {} actions",
        fmt::join(shape_.states, ", "), fmt::join(shape_.actions, ", "), states(), actions()));
  }
}

Layout CompiledModel::layout() const noexcept {
  if (std::holds_alternative<StochasticTable>(table_)) return Layout::stencil;
  return static_cast<Layout>(table_.index());
}

std::size_t CompiledModel::samples() const noexcept {
  const auto* t = std::get_if<StochasticTable>(&table_);
  return t != nullptr ? t->samples() : 1;
}

std::size_t CompiledModel::states() const {
  return std::visit([](const auto& t) { return t.states(); }, table_);
}
std::size_t CompiledModel::actions() const {
  return std::visit([](const auto& t) { return t.actions(); }, table_);
}
std::size_t CompiledModel::rows() const {
  return std::visit([](const auto& t) { return t.rows(); }, table_);
}
std::size_t CompiledModel::bytes() const {
  return std::visit([](const auto& t) { return t.bytes(); }, table_);
}

}  // namespace fuzzyq

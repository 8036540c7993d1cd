// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <string_view>
#include <variant>

#include "fuzzyq/stencil_table.hpp"
#include "fuzzyq/transition_table.hpp"

namespace fuzzyq {

// How a compiled model is stored. All three give the same theta to rounding; they differ in bytes
// per row, which is what bounds the sweep's speed at large grids (docs/PERFORMANCE.md).
enum class Layout {
  csr,        // general sparse rows, double weights: any normalized partition
  csr_float,  // the same with float weights
  stencil,    // base index + d fractions: products of triangular partitions, d <= 8
};

[[nodiscard]] std::string_view to_string(Layout layout) noexcept;
// "csr", "csr-float" or "stencil"; throws std::invalid_argument naming the text otherwise.
[[nodiscard]] Layout parse_layout(std::string_view text);

// A compiled model in one of the layouts, as the solver takes it.
class CompiledModel {
 public:
  using Table = std::variant<TransitionTable, TransitionTableFloat, StencilTable>;
  explicit CompiledModel(Table table) : table_(std::move(table)) {}

  [[nodiscard]] Layout layout() const noexcept { return static_cast<Layout>(table_.index()); }
  [[nodiscard]] const Table& table() const noexcept { return table_; }
  [[nodiscard]] std::size_t states() const;
  [[nodiscard]] std::size_t actions() const;
  [[nodiscard]] std::size_t rows() const;
  [[nodiscard]] std::size_t bytes() const;

 private:
  Table table_;
};

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

#include <array>
#include <cstddef>
#include <string_view>
#include <variant>
#include <vector>

#include "fuzzyq/named_values.hpp"
#include "fuzzyq/stencil_table.hpp"
#include "fuzzyq/stochastic_table.hpp"
#include "fuzzyq/transition_table.hpp"

namespace fuzzyq {

// How a compiled model is stored. All three give the same theta to rounding; they differ in bytes
// per row, which is what bounds the sweep's speed at large grids (docs/PERFORMANCE.md).
enum class Layout {
  csr,        // general sparse rows, double weights: any normalized partition
  csr_float,  // the same with float weights
  stencil,    // base index + d fractions: products of triangular partitions, d <= 8
};

inline constexpr std::array kLayouts = {
    NamedValue<Layout>{Layout::stencil, "stencil", "base state and fractions, up to 8 dimensions"},
    NamedValue<Layout>{Layout::csr, "csr", "sparse rows of double weights, any partition"},
    NamedValue<Layout>{Layout::csr_float, "csr-float", "the same with float weights"},
};

[[nodiscard]] std::string_view to_string(Layout layout) noexcept;
// A name of kLayouts; throws std::invalid_argument naming the text and the known names otherwise.
[[nodiscard]] Layout parse_layout(std::string_view text);

// The grid a table was compiled on: the number of centers of each state dimension and of values
// of each action dimension (their products are the table's states and actions). The serial
// variant's MATLAB order is built from it.
struct GridShape {
  std::vector<std::size_t> states;
  std::vector<std::size_t> actions;
};

// A compiled model in one of the layouts, as the solver takes it: a stochastic model's is a
// StochasticTable, whose sub-rows are in the stencil layout.
class CompiledModel {
 public:
  using Table = std::variant<TransitionTable, TransitionTableFloat, StencilTable, StochasticTable>;
  // An empty shape means a single dimension of each kind. std::invalid_argument when the shape's
  // products disagree with the table.
  explicit CompiledModel(Table table, GridShape shape = {});

  [[nodiscard]] Layout layout() const noexcept;
  // The disturbance nodes per row: 1 for a deterministic model.
  [[nodiscard]] std::size_t samples() const noexcept;
  [[nodiscard]] const Table& table() const noexcept { return table_; }
  [[nodiscard]] const GridShape& shape() const noexcept { return shape_; }
  [[nodiscard]] std::size_t states() const;
  [[nodiscard]] std::size_t actions() const;
  [[nodiscard]] std::size_t rows() const;
  [[nodiscard]] std::size_t bytes() const;

 private:
  Table table_;
  GridShape shape_;
};

}  // namespace fuzzyq

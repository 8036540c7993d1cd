// SPDX-License-Identifier: MIT
#include "fuzzyq/kernels/theta_layout.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace fuzzyq::kernels {

bool split9_fits(const StencilView& table, std::size_t actions) {
  const bool pairs = table.dims >= 3 && table.dims <= kMaxStencilDims &&
                     table.strides.size() == table.dims && table.strides[table.dims - 1] == 1 &&
                     table.wrap.empty();
  return actions == 9 && pairs;
}

ThetaLayout preferred_theta_layout(const StencilView& table, std::size_t actions) {
  return split9_fits(table, actions) && split9_sweeps_built() ? ThetaLayout::split9
                                                              : ThetaLayout::row_major;
}

namespace {
// Positions are computed from (states, actions); a mismatch would write outside `out`.
void check_shape(ThetaLayout layout, std::size_t actions, std::size_t in, std::size_t out,
                 const char* who) {
  if (actions == 0 || in % actions != 0 || in != out ||
      (layout == ThetaLayout::split9 && actions != 9)) {
    throw std::invalid_argument(
        std::string(who) + ": " + std::to_string(in) + " and " + std::to_string(out) +
        " entries for " + std::to_string(actions) + " actions" +
        (layout == ThetaLayout::split9 ? " in the split9 layout (9 only)" : ""));
  }
}
}  // namespace

void to_theta_layout(ThetaLayout layout, std::size_t actions, std::span<const double> row_major,
                     std::span<double> out) {
  check_shape(layout, actions, row_major.size(), out.size(), "to_theta_layout");
  const std::size_t states = row_major.size() / actions;
  for (std::size_t i = 0; i < states; ++i) {
    for (std::size_t j = 0; j < actions; ++j) {
      out[theta_position(layout, states, actions, i, j)] = row_major[i * actions + j];
    }
  }
}

void from_theta_layout(ThetaLayout layout, std::size_t actions, std::span<const double> in,
                       std::span<double> row_major) {
  check_shape(layout, actions, in.size(), row_major.size(), "from_theta_layout");
  const std::size_t states = in.size() / actions;
  for (std::size_t i = 0; i < states; ++i) {
    for (std::size_t j = 0; j < actions; ++j) {
      row_major[i * actions + j] = in[theta_position(layout, states, actions, i, j)];
    }
  }
}

}  // namespace fuzzyq::kernels

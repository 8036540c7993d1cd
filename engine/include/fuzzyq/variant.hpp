// SPDX-License-Identifier: MIT
#pragma once

// The six variants of fuzzy Q-iteration are two independent choices: the sweep (Jacobi, the
// paper's Algorithm 1; Gauss-Seidel, its Algorithm 2; block Gauss-Seidel between them) and the row
// rule (the paper's, or each row's own term solved exactly: kernels/row_rule.hpp). A Variant names
// one pair; kVariants is the one table of the pairs and their names, which the parser, the
// printers, the command line's messages and Python's read.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzyq/kernels/row_rule.hpp"

namespace fuzzyq {

enum class Variant { parallel, serial, parallel_self, serial_self, block_gs, block_gs_self };

enum class Sweep {
  jacobi,              // every entry from theta_tau, rows split over threads (Algorithm 1)
  gauss_seidel,        // in place, rows in the serial order, one thread (Algorithm 2)
  block_gauss_seidel,  // one block of states per thread, in place within a block, Jacobi between
};

struct VariantSpec {
  Variant variant;
  std::string_view name;  // as the command line, Python, results.json and checkpoints spell it
  Sweep sweep;
  kernels::RowRule rule;
};

// In the order of the enumeration.
inline constexpr std::array kVariants = {
    VariantSpec{Variant::parallel, "parallel", Sweep::jacobi, kernels::RowRule::paper},
    VariantSpec{Variant::serial, "serial", Sweep::gauss_seidel, kernels::RowRule::paper},
    VariantSpec{Variant::parallel_self, "parallel-self", Sweep::jacobi, kernels::RowRule::self},
    VariantSpec{Variant::serial_self, "serial-self", Sweep::gauss_seidel, kernels::RowRule::self},
    VariantSpec{Variant::block_gs, "block-gs", Sweep::block_gauss_seidel, kernels::RowRule::paper},
    VariantSpec{Variant::block_gs_self, "block-gs-self", Sweep::block_gauss_seidel,
                kernels::RowRule::self},
};

[[nodiscard]] constexpr const VariantSpec& spec_of(Variant v) noexcept {
  return kVariants[static_cast<std::size_t>(v)];
}
[[nodiscard]] constexpr Sweep sweep_of(Variant v) noexcept { return spec_of(v).sweep; }
[[nodiscard]] constexpr kernels::RowRule rule_of(Variant v) noexcept { return spec_of(v).rule; }
// The variant of a sweep and a rule (every pair is one).
[[nodiscard]] constexpr Variant variant_of(Sweep sweep, kernels::RowRule rule) noexcept {
  for (const VariantSpec& s : kVariants) {
    if (s.sweep == sweep && s.rule == rule) return s.variant;
  }
  return Variant::parallel;  // not reached: the table holds every pair
}

// Whether a variant sweeps all rows in place on one thread (Gauss-Seidel).
[[nodiscard]] constexpr bool is_serial(Variant v) noexcept {
  return sweep_of(v) == Sweep::gauss_seidel;
}
// Whether it solves each row's own term exactly.
[[nodiscard]] constexpr bool is_self(Variant v) noexcept {
  return rule_of(v) == kernels::RowRule::self;
}
// Whether it is block Gauss-Seidel (its blocks are its threads: the result depends on their
// number, and on nothing else).
[[nodiscard]] constexpr bool is_block(Variant v) noexcept {
  return sweep_of(v) == Sweep::block_gauss_seidel;
}

[[nodiscard]] constexpr std::string_view to_string(Variant v) noexcept { return spec_of(v).name; }
// The names of kVariants, comma-separated: "parallel, serial, ..." (for messages and help).
[[nodiscard]] std::string variant_names();
// A variant's name; std::invalid_argument naming the text and the known names otherwise.
[[nodiscard]] Variant parse_variant(std::string_view text);
// "both" (the paper's parallel and serial), "all", or a comma-separated list of variants, each
// once; std::invalid_argument naming the item otherwise.
[[nodiscard]] std::vector<Variant> parse_variants(std::string_view text);
// The text parse_variants reads back as `variants`: a comma-separated list.
[[nodiscard]] std::string variants_text(const std::vector<Variant>& variants);

}  // namespace fuzzyq

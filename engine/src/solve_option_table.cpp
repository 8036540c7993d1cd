// SPDX-License-Identifier: MIT
#include "fuzzyq/solve_option_table.hpp"

#include <stdexcept>
#include <string>

namespace fuzzyq {

const SolveOptionSpec& solve_option(std::string_view keyword) {
  for (const SolveOptionSpec& o : kSolveOptions) {
    if (o.keyword == keyword) return o;
  }
  throw std::logic_error("no solve option '" + std::string(keyword) + "' in kSolveOptions");
}

}  // namespace fuzzyq

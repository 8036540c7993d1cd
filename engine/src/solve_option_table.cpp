// SPDX-License-Identifier: MIT
#include "fuzzyq/solve_option_table.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/solver_options.hpp"
#include "fuzzyq/variant.hpp"

namespace fuzzyq {

const SolveOptionSpec& solve_option(std::string_view keyword) {
  for (const SolveOptionSpec& o : kSolveOptions) {
    if (o.keyword == keyword) return o;
  }
  throw std::logic_error("no solve option '" + std::string(keyword) + "' in kSolveOptions");
}

std::string option_help(const SolveOptionSpec& option) {
  const std::pair<std::string_view, std::string> tables[] = {
      {"{variants}", variant_names()},
      {"{sweep_orders}", described(kSweepOrders)},
      {"{serial_orders}", described(kSerialOrders)},
      {"{plans}", described(kPlanModes)},
      {"{layouts}", described(kLayouts)},
      {"{certificates}", described(kCertificates)},
  };
  std::string help(option.help);
  for (const auto& [key, names] : tables) {
    for (auto at = help.find(key); at != std::string::npos; at = help.find(key, at + names.size()))
      help.replace(at, key.size(), names);
  }
  return help;
}

std::string_view option_name(FrontEnd front, std::string_view keyword) {
  const SolveOptionSpec& o = solve_option(keyword);
  return front == FrontEnd::command_line && !o.flag.empty() ? o.flag : o.keyword;
}

std::string option_text(FrontEnd front, std::string_view keyword, std::string_view value,
                        bool is_str) {
  const std::string name(option_name(front, keyword));
  if (front == FrontEnd::command_line) return name + " '" + std::string(value) + "'";
  return is_str ? name + " = '" + std::string(value) + "'" : name + " = " + std::string(value);
}

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#include "problems_command.hpp"

#include <fmt/format.h>
#include <memory>

#include "fuzzyq/problems/registry.hpp"

namespace fuzzyq::cli {

void add_problems_command(CLI::App& app) {
  auto verbose = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("problems", "List the built-in problems");
  cmd->add_flag("--parameters", *verbose, "Also list each problem's parameters and ranges");
  cmd->callback([verbose] {
    for (const BuiltinProblem& p : builtin_problems()) {
      const Problem problem = make_problem(p.name);
      std::string grid;
      for (std::size_t k = 0; k < problem.partition.dims(); ++k)
        grid += fmt::format("{}{}", k ? " x " : "", problem.partition.dim(k).size());
      fmt::print("{:<20} {}\n{:<20} {} centers, {} actions, gamma {}, delta {}\n", p.name,
                 p.description, "", grid, problem.actions.size(), p.defaults.gamma,
                 p.defaults.delta);
      if (*verbose) {
        for (const ParameterSpec& s : p.parameters) {
          fmt::print("{:<22}{:<18} {:<12} [{}, {}]  {}\n", "", s.name, s.value, s.min, s.max,
                     s.description);
        }
      }
    }
  });
}

}  // namespace fuzzyq::cli

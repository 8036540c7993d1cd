// SPDX-License-Identifier: MIT
#include "results_json.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "fuzzyq/atomic_file.hpp"

namespace fuzzyq::cli {

nlohmann::json problem_json(const Problem& problem) {
  const auto state_names = problem.model->state_names();
  const auto action_names = problem.model->action_names();
  nlohmann::json centers = nlohmann::json::array();
  for (std::size_t k = 0; k < problem.partition.dims(); ++k) {
    centers.push_back(problem.partition.dim(k).centers());
  }
  nlohmann::json actions = nlohmann::json::array();
  for (std::size_t j = 0; j < problem.actions.size(); ++j)
    actions.push_back(problem.actions.action(j));
  return {
      {"problem", problem.name},
      {"state_names", state_names},
      {"action_names", action_names},
      {"sample_time", problem.model->sample_time()},
      {"centers", centers},
      {"actions", actions},
      {"theta_shape", {problem.partition.size(), problem.actions.size()}},
      {"theta_rows",
       fmt::format("states in lexicographic order of their per-dimension center indices over ({}), "
                   "the last dimension fastest",
                   fmt::join(state_names, ", "))},
      {"theta_cols", fmt::format("actions in lexicographic order over ({}), the last fastest; "
                                 "see 'actions'",
                                 fmt::join(action_names, ", "))},
  };
}

nlohmann::json solve_json(const SolveResult& r, const SolverOptions& options) {
  return {
      {"iterations", r.iterations},
      {"final_delta", r.final_delta()},
      {"converged", r.converged()},
      {"stop_reason", std::string(to_string(r.stop_reason))},
      {"bound", r.error_bound(options.gamma)},
      {"deltas", r.deltas},
      {"seconds", {{"solve", r.seconds}}},
      {"threads", r.threads},
  };
}

void write_json(const std::filesystem::path& path, const nlohmann::json& doc) {
  write_file_atomically(path, [&](std::ostream& out) { out << doc.dump(2) << '\n'; });
}

}  // namespace fuzzyq::cli

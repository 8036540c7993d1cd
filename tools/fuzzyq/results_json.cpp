// SPDX-License-Identifier: MIT
#include "results_json.hpp"

#include "fuzzyq/atomic_file.hpp"

namespace fuzzyq::cli {

nlohmann::json problem_json(const Problem& problem) {
  const Model& m = *problem.model;
  nlohmann::json centers = nlohmann::json::array();
  for (std::size_t k = 0; k < problem.partition.dims(); ++k) {
    centers.push_back(problem.partition.dim(k).centers());
  }
  nlohmann::json actions = nlohmann::json::array();
  for (std::size_t j = 0; j < problem.actions.size(); ++j)
    actions.push_back(problem.actions.action(j));
  return {{"problem", problem.name},
          {"model", m.name()},
          {"state_names", m.state_names()},
          {"state_units", m.state_units()},
          {"action_names", m.action_names()},
          {"action_units", m.action_units()},
          {"sample_time", m.sample_time()},
          {"centers", centers},
          {"actions", actions}};
}

void write_json(const std::filesystem::path& path, const nlohmann::json& doc) {
  write_file_atomically(path, [&](std::ostream& out) { out << doc.dump(2) << '\n'; });
}

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#include "solution_files.hpp"

#include <fmt/format.h>
#include <fstream>

#include "cli_parse.hpp"
#include "fuzzyq/npy.hpp"
#include "fuzzyq/problem_registry.hpp"
#include "fuzzyq/version.hpp"
#include "results_json.hpp"

namespace fuzzyq::cli {

nlohmann::json problem_identity(const Problem& problem, const std::string& grid) {
  nlohmann::json doc = problem_json(problem);
  doc["format"] = kSolutionFormat;
  doc["format_version"] = kSolutionFormatVersion;
  doc["grid"] = grid.empty() ? nlohmann::json(nullptr) : nlohmann::json(grid);
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [name, value] : problem.model->parameters()) params[name] = value;
  doc["problem_parameters"] = params;
  return doc;
}

void save_solution(const std::filesystem::path& dir, const Problem& problem,
                   const std::string& grid, const SolverOptions& options,
                   const std::vector<SolveResult>& results, const nlohmann::json& extra) {
  nlohmann::json doc = problem_identity(problem, grid);
  doc["library_version"] = version();
  doc["gamma"] = options.gamma;
  doc["delta"] = options.delta;
  doc["max_iter"] = options.max_iter;
  doc["variants"] = nlohmann::json::object();
  std::filesystem::create_directories(dir);
  for (const SolveResult& r : results) {
    const std::string name(to_string(r.variant));
    const auto npy = dir / fmt::format("theta-{}.npy", name);
    write_npy(npy, r.theta, r.states, r.actions);
    doc["variants"][name] = solve_json(r, options);
    doc["variants"][name]["theta_file"] = npy.filename().string();
  }
  doc.update(extra);
  write_json(dir / "results.json", doc);
}

Solution load_solution(const std::filesystem::path& dir, const std::string& variant) {
  const auto file = dir / "results.json";
  const auto bad = [&](const std::string& what) {
    return UsageError(fmt::format("solution '{}': {}", file.string(), what));
  };
  std::ifstream in(file);
  if (!in) throw UsageError(fmt::format("cannot open solution '{}'", file.string()));
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw bad(fmt::format("not valid JSON ({})", e.what()));
  }
  try {
    if (!doc.is_object() || doc.value("format", "") != kSolutionFormat) {
      throw bad(fmt::format("format is '{}', not '{}'",
                            doc.is_object() ? doc.value("format", "") : "", kSolutionFormat));
    }
    const int version = doc.at("format_version").get<int>();
    if (version != kSolutionFormatVersion) {
      throw bad(fmt::format("format_version {} is not supported (this fuzzyq reads version {})",
                            version, kSolutionFormatVersion));
    }
    const std::string grid = doc.at("grid").is_null() ? "" : doc.at("grid").get<std::string>();
    Problem p = make_problem(doc.at("problem").get<std::string>());
    if (!grid.empty())
      p = with_uniform_grid(std::move(p), parse_counts(grid, "grid", p.model->state_dim(), 2));
    const nlohmann::json now = problem_identity(p, grid);
    for (const char* field : {"centers", "actions", "problem_parameters", "theta_shape"}) {
      if (doc.at(field) != now.at(field)) {
        throw bad(fmt::format("its '{}' differ from those of problem '{}' in this fuzzyq", field,
                              p.name));
      }
    }
    const double gamma = doc.at("gamma").get<double>();
    const auto& variants = doc.at("variants");
    const std::string chosen = !variant.empty()              ? variant
                               : variants.contains("serial") ? "serial"
                                                             : "parallel";
    if (!variants.contains(chosen)) throw bad(fmt::format("it holds no '{}' variant", chosen));
    const auto npy = dir / variants.at(chosen).at("theta_file").get<std::string>();
    NpyMatrix m;
    try {
      m = read_npy(npy);
    } catch (const std::exception& e) {
      throw bad(e.what());
    }
    if (m.rows != p.partition.size() || m.cols != p.actions.size()) {
      throw bad(fmt::format("'{}' has shape ({}, {}) but the problem needs ({}, {})", npy.string(),
                            m.rows, m.cols, p.partition.size(), p.actions.size()));
    }
    return Solution{dir, std::move(doc), std::move(p), chosen, std::move(m.data), gamma};
  } catch (const nlohmann::json::exception& e) {
    throw bad(fmt::format("a field is missing or of the wrong type ({})", e.what()));
  } catch (const std::invalid_argument& e) {
    throw bad(e.what());
  }
}

}  // namespace fuzzyq::cli

// SPDX-License-Identifier: MIT
#include "table_files.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <fstream>
#include <type_traits>

#include "cli_parse.hpp"
#include "fuzzyq/npy.hpp"
#include "results_json.hpp"
#include "solution_files.hpp"

namespace fuzzyq::cli {

namespace {
template <class T>
void write_array(const std::filesystem::path& dir, const char* name, const std::vector<T>& v,
                 nlohmann::json& files) {
  write_npy_vector<T>(dir / fmt::format("{}.npy", name), v);
  files[name] = fmt::format("{}.npy", name);
}
}  // namespace

void write_table(const std::filesystem::path& dir, const Problem& problem, const std::string& grid,
                 const CompiledModel& model, double compile_seconds) {
  std::filesystem::create_directories(dir);
  nlohmann::json doc = problem_identity(problem, grid);
  doc["layout"] = std::string(to_string(model.layout()));
  doc["rows"] = model.rows();
  doc["states"] = model.states();
  doc["bytes"] = model.bytes();
  doc["seconds"] = compile_seconds;
  nlohmann::json files = nlohmann::json::object();
  std::visit(
      [&](const auto& t) {
        using Table = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<Table, StencilTable>) {
          write_array(dir, "strides", t.strides(), files);
          write_array(dir, "base", t.base(), files);
          write_array(dir, "frac", t.frac(), files);
          write_array(dir, "terminal", t.terminal(), files);
        } else {
          write_array(dir, "row_ptr", t.row_ptr(), files);
          write_array(dir, "col", t.col(), files);
          write_array(dir, "weight", t.weight(), files);
          write_array(dir, "terminal", t.terminal(), files);
        }
        write_array(dir, "reward", t.reward(), files);
      },
      model.table());
  doc["files"] = files;
  // table.json last: a directory without it is not a table.
  write_json(dir / "table.json", doc);
}

CompiledModel read_table(const std::filesystem::path& dir, const Problem& problem,
                         const std::string& grid) {
  const auto file = dir / "table.json";
  const auto bad = [&](const std::string& what) {
    return UsageError(fmt::format("table '{}': {}", file.string(), what));
  };
  std::ifstream in(file);
  if (!in) throw UsageError(fmt::format("cannot open table '{}'", file.string()));
  try {
    const nlohmann::json doc = nlohmann::json::parse(in);
    const nlohmann::json want = problem_identity(problem, grid);
    for (const char* field : {"format", "format_version", "problem", "grid", "centers", "actions",
                              "problem_parameters"}) {
      if (doc.at(field) != want.at(field)) {
        throw bad(fmt::format("its '{}' ({}) differs from this problem's ({})", field,
                              doc.at(field).dump().substr(0, 80),
                              want.at(field).dump().substr(0, 80)));
      }
    }
    const auto path = [&](const char* name) {
      return dir / doc.at("files").at(name).get<std::string>();
    };
    const Layout layout = parse_layout(doc.at("layout").get<std::string>());
    const std::size_t states = problem.partition.size(), actions = problem.actions.size();
    switch (layout) {
      case Layout::csr:
        return CompiledModel(TransitionTable(
            states, actions, read_npy_vector<std::uint64_t>(path("row_ptr")),
            read_npy_vector<std::int32_t>(path("col")), read_npy_vector<double>(path("weight")),
            read_npy_vector<double>(path("reward")),
            read_npy_vector<std::uint8_t>(path("terminal"))));
      case Layout::csr_float:
        return CompiledModel(TransitionTableFloat(
            states, actions, read_npy_vector<std::uint64_t>(path("row_ptr")),
            read_npy_vector<std::int32_t>(path("col")), read_npy_vector<float>(path("weight")),
            read_npy_vector<double>(path("reward")),
            read_npy_vector<std::uint8_t>(path("terminal"))));
      case Layout::stencil:
        break;
    }
    return CompiledModel(StencilTable(
        states, actions, read_npy_vector<std::int64_t>(path("strides")),
        read_npy_vector<std::int32_t>(path("base")), read_npy_vector<double>(path("frac")),
        read_npy_vector<double>(path("reward")), read_npy_vector<std::uint8_t>(path("terminal"))));
  } catch (const nlohmann::json::exception& e) {
    throw bad(fmt::format("a field is missing or of the wrong type ({})", e.what()));
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception& e) {
    throw bad(e.what());
  }
}

}  // namespace fuzzyq::cli

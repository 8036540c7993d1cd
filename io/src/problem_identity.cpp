// SPDX-License-Identifier: MIT
#include "problem_identity.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/text_file.hpp"
#include "fuzzyq/theta_checksum.hpp"

namespace fuzzyq::detail {

nlohmann::json problem_identity(const Problem& problem) {
  const Model& m = *problem.model;
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [name, value] : m.parameters()) params[name] = value;
  nlohmann::json centers = nlohmann::json::array(), periods = nlohmann::json::array();
  for (std::size_t k = 0; k < problem.partition.dims(); ++k) {
    const TriangularPartition& d = problem.partition.dim(k);
    centers.push_back(d.centers());
    periods.push_back(d.is_periodic() ? nlohmann::json(d.period()) : nlohmann::json(nullptr));
  }
  nlohmann::json actions = nlohmann::json::array();
  for (std::size_t j = 0; j < problem.actions.size(); ++j)
    actions.push_back(problem.actions.action(j));
  const auto state_names = m.state_names();
  const auto action_names = m.action_names();
  const std::string definition = m.definition();
  return {
      {"problem", problem.name},
      {"model",
       {{"name", m.name()},
        {"parameters", params},
        {"definition", definition.empty() ? nlohmann::json(nullptr) : nlohmann::json(definition)}}},
      {"state_names", state_names},
      {"state_units", m.state_units()},
      {"action_names", action_names},
      {"action_units", m.action_units()},
      {"sample_time", m.sample_time()},
      {"centers", centers},
      {"periods", periods},
      {"action_values", problem.actions.values()},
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

namespace {
void compare_identity(const nlohmann::json& doc, const Problem& problem, const std::string& file) {
  const nlohmann::json now = problem_identity(problem);
  const auto differs = [&](const std::string& what, const nlohmann::json& saved,
                           const nlohmann::json& here) {
    return InputError(fmt::format("'{}': its {} is {}, but problem '{}' has {}", file, what,
                                  saved.dump().substr(0, 120), problem.name,
                                  here.dump().substr(0, 120)));
  };
  const nlohmann::json& model = doc.at("model");
  if (model.at("name") != now["model"]["name"]) {
    throw differs("model name", model.at("name"), now["model"]["name"]);
  }
  // Parameters one by one, so that the message names the one that changed.
  const nlohmann::json& saved_params = model.at("parameters");
  const nlohmann::json& params = now["model"]["parameters"];
  for (const auto& [name, value] : params.items()) {
    if (!saved_params.contains(name) || saved_params.at(name) != value) {
      throw InputError(
          fmt::format("'{}': model parameter '{}' is {} there but {} in problem '{}'", file, name,
                      saved_params.contains(name) ? saved_params.at(name).dump() : "missing",
                      value.dump(), problem.name));
    }
  }
  for (const auto& [name, value] : saved_params.items()) {
    if (!params.contains(name)) {
      throw InputError(fmt::format("'{}': model parameter '{}' = {} is unknown to problem '{}'",
                                   file, name, value.dump(), problem.name));
    }
  }
  if (model.at("definition") != now["model"]["definition"]) {
    // Named by its first line that differs: a definition is source text (and, for a model written
    // in Python, a last line with its behaviour's fingerprint), often the same but for one line.
    const auto lines = [](const nlohmann::json& d) {
      std::vector<std::string> out;
      std::string text = d.is_string() ? d.get<std::string>() : d.dump(), line;
      std::istringstream in(text);
      while (std::getline(in, line)) out.push_back(line);
      return out;
    };
    const std::vector<std::string> saved = lines(model.at("definition")),
                                   here = lines(now["model"]["definition"]);
    std::size_t k = 0;
    while (k < saved.size() && k < here.size() && saved[k] == here[k]) ++k;
    const auto at = [&](const std::vector<std::string>& v) {
      return k < v.size() ? nlohmann::json(v[k]).dump().substr(0, 120) : std::string("(no line)");
    };
    throw InputError(fmt::format(
        "'{}': its model definition differs from problem '{}''s at line {}: {} there, {} here",
        file, problem.name, k + 1, at(saved), at(here)));
  }
  for (const char* field :
       {"state_names", "action_names", "centers", "periods", "actions", "theta_shape"}) {
    if (doc.at(field) != now.at(field)) {
      throw differs(fmt::format("'{}'", field), doc.at(field), now.at(field));
    }
  }
}
}  // namespace

void check_identity(const nlohmann::json& doc, const Problem& problem, const std::string& file) {
  try {
    compare_identity(doc, problem, file);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(
        fmt::format("'{}': the problem's identity is missing or damaged ({})", file, e.what()));
  }
}

nlohmann::json read_json_file(const std::string& file) {
  const std::filesystem::path path(file), dir = path.parent_path();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    // Say which part is missing: a directory that is not there is a typo, one without the file
    // is not a command's output.
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
      throw IoError(
          fmt::format("cannot open '{}': there is no directory '{}'", file, dir.string()));
    }
    throw IoError(
        fmt::format("cannot open '{}': '{}' holds no {} (is it a directory a fuzzyq "
                    "command wrote?)",
                    file, dir.string(), path.filename().string()));
  }
  const std::string text = read_text_file(path, kMaxJsonFileBytes, "JSON file");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("'{}' is not valid JSON ({})", file, e.what()));
  }
}

void merge_json(nlohmann::json& doc, std::string_view extra) {
  nlohmann::json e;
  try {
    e = nlohmann::json::parse(extra);
  } catch (const nlohmann::json::exception& ex) {
    throw InputError(fmt::format("extra metadata is not valid JSON ({})", ex.what()));
  }
  if (!e.is_object()) throw InputError("extra metadata is not a JSON object");
  doc.update(e);
}

void write_json_file(const std::string& file, const nlohmann::json& doc) {
  write_file_atomically(file, [&](std::ostream& out) { out << doc.dump(2) << '\n'; });
}

std::string fnv1a_hex(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return fmt::format("{:016x}", h);
}

std::string theta_hash(std::span<const double> theta) {
  return theta_checksum_hex(theta_checksum(theta));
}

std::string content_hash(const nlohmann::json& doc, const std::string& key) {
  nlohmann::json copy = doc;
  copy.erase(key);
  return fnv1a_hex(copy.dump());
}

}  // namespace fuzzyq::detail

namespace fuzzyq {

std::uint64_t theta_checksum(std::span<const double> block, std::uint64_t so_far) noexcept {
  const auto* bytes = reinterpret_cast<const unsigned char*>(block.data());
  for (std::size_t k = 0; k < block.size_bytes(); ++k) {
    so_far ^= bytes[k];
    so_far *= 1099511628211ULL;
  }
  return so_far;
}

std::string theta_checksum_hex(std::uint64_t checksum) { return fmt::format("{:016x}", checksum); }

}  // namespace fuzzyq

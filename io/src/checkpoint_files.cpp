// SPDX-License-Identifier: MIT
#include "fuzzyq/checkpoint_files.hpp"

#include <fmt/format.h>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/npy.hpp"
#include "fuzzyq/version.hpp"
#include "problem_identity.hpp"

namespace fuzzyq {

namespace {

// The options that decide the iterates, by name.
nlohmann::json deciding_options(const SolverOptions& o) {
  return {{"gamma", o.gamma},
          {"delta", o.delta},
          {"bound", o.bound},
          {"serial_order", std::string(to_string(o.serial_order))},
          {"sweep_order", std::string(to_string(o.sweep_order))}};
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

std::uint64_t checkpoint_hash(const Problem& problem, const SolverOptions& options) {
  return fnv1a(detail::problem_identity(problem).dump() + deciding_options(options).dump());
}

void write_checkpoint(const std::filesystem::path& dir, const Problem& problem,
                      const SolverOptions& options, const std::vector<CheckpointEntry>& entries) {
  nlohmann::json doc = detail::problem_identity(problem);
  doc["format"] = kCheckpointFormat;
  doc["format_version"] = kCheckpointFormatVersion;
  doc["library_version"] = version();
  doc["options"] = deciding_options(options);
  doc["hash"] = fmt::format("{:016x}", checkpoint_hash(problem, options));
  doc["variants"] = nlohmann::json::object();
  replace_directory(
      dir,
      [](const std::filesystem::path& d) { return std::filesystem::exists(d / "checkpoint.json"); },
      [&](const std::filesystem::path& tmp) {
        for (const CheckpointEntry& e : entries) {
          const std::string name(to_string(e.variant));
          const std::string file = fmt::format("theta-{}.npy", name);
          const std::size_t rows = problem.partition.size(), cols = problem.actions.size();
          if (!e.start.theta.empty()) write_npy(tmp / file, e.start.theta, rows, cols);
          doc["variants"][name] = {{"iterations", e.start.iterations},
                                   {"deltas", e.start.deltas},
                                   {"threads", e.threads},
                                   {"theta_file", e.start.theta.empty() ? "" : file},
                                   {"theta_fnv1a", detail::theta_hash(e.start.theta)}};
        }
        // The checksum of everything recorded: a delta or an iteration count edited by hand
        // would make a resume stop early and report it converged.
        doc["content_fnv1a"] = detail::content_hash(doc, "content_fnv1a");
        detail::write_json_file((tmp / "checkpoint.json").string(), doc);
      });
}

std::vector<CheckpointEntry> read_checkpoint(const std::filesystem::path& dir,
                                             const Problem& problem, const SolverOptions& options) {
  const std::string file = (dir / "checkpoint.json").string();
  const auto bad = [&](const std::string& what) {
    return InputError(fmt::format("checkpoint '{}': {}", file, what));
  };
  const nlohmann::json doc = detail::read_json_file(file);
  try {
    if (doc.at("format") != kCheckpointFormat ||
        doc.at("format_version") != kCheckpointFormatVersion) {
      throw bad(
          fmt::format("not a '{}' of version {}", kCheckpointFormat, kCheckpointFormatVersion));
    }
    detail::check_identity(doc, problem, file);
    const nlohmann::json now = deciding_options(options);
    for (const auto& [name, value] : now.items()) {
      if (doc.at("options").at(name) != value) {
        throw bad(fmt::format("it was solved with {} = {}, this solve asks {}", name,
                              doc.at("options").at(name).dump(), value.dump()));
      }
    }
    if (doc.at("hash") != fmt::format("{:016x}", checkpoint_hash(problem, options))) {
      throw bad("its hash differs from this problem's and options' (damaged?)");
    }
    if (doc.at("content_fnv1a") != detail::content_hash(doc, "content_fnv1a")) {
      throw bad(
          "its content does not match its checksum content_fnv1a: it was edited or "
          "damaged, and none of its values is believed (start the solve again)");
    }
    std::vector<CheckpointEntry> entries;
    for (const auto& [name, v] : doc.at("variants").items()) {
      CheckpointEntry e;
      e.variant = parse_variant(name);
      e.threads = v.at("threads").get<int>();
      e.start.iterations = v.at("iterations").get<int>();
      e.start.deltas = v.at("deltas").get<std::vector<double>>();
      if (e.start.iterations < 0 ||
          e.start.deltas.size() != static_cast<std::size_t>(e.start.iterations)) {
        throw bad(fmt::format("{}: {} deltas for {} sweeps", name, e.start.deltas.size(),
                              e.start.iterations));
      }
      for (double d : e.start.deltas) {
        if (!std::isfinite(d) || d < 0.0) throw bad(fmt::format("{}: a delta of {}", name, d));
      }
      const std::string theta_file = v.at("theta_file").get<std::string>();
      if (e.start.iterations > 0) {
        if (theta_file.empty() || theta_file.find('/') != std::string::npos || theta_file == "." ||
            theta_file == "..") {
          throw bad(fmt::format("{}: theta_file '{}' is not a file name inside the checkpoint",
                                name, theta_file));
        }
        const NpyMatrix m = read_npy(dir / theta_file);
        if (m.rows != problem.partition.size() || m.cols != problem.actions.size()) {
          throw bad(fmt::format("'{}' has shape ({}, {}), the problem needs ({}, {})", theta_file,
                                m.rows, m.cols, problem.partition.size(), problem.actions.size()));
        }
        require_finite(m, dir / theta_file);
        if (detail::theta_hash(m.data) != v.at("theta_fnv1a").get<std::string>()) {
          throw bad(
              fmt::format("{}: '{}' does not match its checksum theta_fnv1a: it was edited, "
                          "damaged or swapped with another variant's",
                          name, theta_file));
        }
        e.start.theta = m.data;
      }
      entries.push_back(std::move(e));
    }
    return entries;
  } catch (const nlohmann::json::exception& e) {
    throw bad(fmt::format("a field is missing or of the wrong type ({})", e.what()));
  } catch (const IoError&) {
    throw;
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw bad(e.what());
  }
}

}  // namespace fuzzyq

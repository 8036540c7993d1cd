// SPDX-License-Identifier: MIT
#include "fuzzyq/checkpoint_files.hpp"

#include <fmt/format.h>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/npy.hpp"
#include "fuzzyq/value_order.hpp"
#include "fuzzyq/version.hpp"
#include "problem_identity.hpp"

namespace fuzzyq {

namespace {

// The options that decide the iterates, by name.
nlohmann::json deciding_options(const SolverOptions& o) {
  nlohmann::json d = {{"gamma", o.gamma},
                      {"delta", o.delta},
                      {"bound", o.bound},
                      {"serial_order", std::string(to_string(o.serial_order))},
                      {"sweep_order", std::string(to_string(o.sweep_order))}};
  // Only when it is not the default, so that checkpoints written before it existed still match.
  if (o.certificate != Certificate::contraction)
    d["certificate"] = std::string(to_string(o.certificate));
  return d;
}

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

// The checksum order_fnv1a records: FNV-1a over the order's int32 bytes, as 16 hex digits.
std::string order_hash(std::span<const std::int32_t> order) {
  return fmt::format("{:016x}", fnv1a(std::string_view(reinterpret_cast<const char*>(order.data()),
                                                       order.size() * sizeof(std::int32_t))));
}

// A file name a checkpoint records: a plain name inside the checkpoint.
bool inside_checkpoint(const std::string& name) {
  return !name.empty() && name.find('/') == std::string::npos && name != "." && name != "..";
}

}  // namespace

std::uint64_t checkpoint_hash(const Problem& problem, const SolverOptions& options) {
  return fnv1a(detail::problem_identity(problem).dump() + deciding_options(options).dump());
}

void write_checkpoint_record(const std::filesystem::path& tmp, const Problem& problem,
                             const SolverOptions& options,
                             const std::vector<CheckpointRecord>& records) {
  nlohmann::json doc = detail::problem_identity(problem);
  doc["format"] = kCheckpointFormat;
  doc["format_version"] = kCheckpointFormatVersion;
  doc["library_version"] = version();
  doc["options"] = deciding_options(options);
  doc["hash"] = fmt::format("{:016x}", checkpoint_hash(problem, options));
  doc["variants"] = nlohmann::json::object();
  for (const CheckpointRecord& r : records) {
    doc["variants"][std::string(to_string(r.variant))] = {{"iterations", r.iterations},
                                                          {"deltas", r.deltas},
                                                          {"threads", r.threads},
                                                          {"theta_file", r.theta_file},
                                                          {"theta_fnv1a", r.theta_fnv1a}};
    if (!r.order_file.empty()) {
      doc["variants"][std::string(to_string(r.variant))]["order_file"] = r.order_file;
      doc["variants"][std::string(to_string(r.variant))]["order_fnv1a"] = r.order_fnv1a;
    }
    if (r.span) {
      doc["variants"][std::string(to_string(r.variant))]["span"] = {
          {"change_low", r.span->change_low},
          {"change_high", r.span->change_high},
          {"shift", r.span->shift}};
    }
  }
  // The checksum of everything recorded: a delta or an iteration count edited by hand would make
  // a resume stop early and report it converged.
  doc["content_fnv1a"] = detail::content_hash(doc, "content_fnv1a");
  detail::write_json_file((tmp / "checkpoint.json").string(), doc);
}

void write_checkpoint(const std::filesystem::path& dir, const Problem& problem,
                      const SolverOptions& options, const std::vector<CheckpointEntry>& entries) {
  replace_directory(
      dir,
      [](const std::filesystem::path& d) { return std::filesystem::exists(d / "checkpoint.json"); },
      [&](const std::filesystem::path& tmp) {
        std::vector<CheckpointRecord> records;
        for (const CheckpointEntry& e : entries) {
          CheckpointRecord r{e.variant, e.threads, e.start.iterations, e.start.deltas, {}, {}};
          r.span = e.start.span;
          r.theta_fnv1a = detail::theta_hash(e.start.theta);
          if (!e.start.theta.empty()) {
            r.theta_file = fmt::format("theta-{}.npy", to_string(e.variant));
            write_npy(tmp / r.theta_file, e.start.theta, problem.partition.size(),
                      problem.actions.size());
          }
          if (!e.start.value_order.empty()) {
            r.order_file = fmt::format("order-{}.npy", to_string(e.variant));
            r.order_fnv1a = order_hash(e.start.value_order);
            write_npy_vector<std::int32_t>(tmp / r.order_file, e.start.value_order);
          }
          records.push_back(std::move(r));
        }
        write_checkpoint_record(tmp, problem, options, records);
      });
}

std::vector<CheckpointRecord> read_checkpoint_record(const std::filesystem::path& dir,
                                                     const Problem& problem,
                                                     const SolverOptions& options) {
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
    // Recorded only when not the default (deciding_options), so compared here on its own.
    const std::string certificate = doc.at("options").value("certificate", "contraction");
    if (certificate != to_string(options.certificate)) {
      throw bad(fmt::format("it was solved with certificate = \"{}\", this solve asks \"{}\"",
                            certificate, to_string(options.certificate)));
    }
    if (doc.at("hash") != fmt::format("{:016x}", checkpoint_hash(problem, options))) {
      throw bad("its hash differs from this problem's and options' (damaged?)");
    }
    if (doc.at("content_fnv1a") != detail::content_hash(doc, "content_fnv1a")) {
      throw bad(
          "its content does not match its checksum content_fnv1a: it was edited or "
          "damaged, and none of its values is believed (start the solve again)");
    }
    std::vector<CheckpointRecord> records;
    for (const auto& [name, v] : doc.at("variants").items()) {
      CheckpointRecord r;
      r.variant = parse_variant(name);
      r.threads = v.at("threads").get<int>();
      r.iterations = v.at("iterations").get<int>();
      r.deltas = v.at("deltas").get<std::vector<double>>();
      r.theta_file = v.at("theta_file").get<std::string>();
      r.theta_fnv1a = v.at("theta_fnv1a").get<std::string>();
      if (v.contains("order_file")) {
        r.order_file = v.at("order_file").get<std::string>();
        r.order_fnv1a = v.at("order_fnv1a").get<std::string>();
        if (!inside_checkpoint(r.order_file)) {
          throw bad(fmt::format("{}: order_file '{}' is not a file name inside the checkpoint",
                                name, r.order_file));
        }
        if (options.serial_order != SerialOrder::value) {
          throw bad(fmt::format("{}: an order_file for serial_order = {}, not value", name,
                                to_string(options.serial_order)));
        }
      }
      if (const auto span = v.find("span"); span != v.end()) {
        r.span = SpanRecord{span->at("change_low").get<double>(),
                            span->at("change_high").get<double>(), span->at("shift").get<double>()};
        if (!std::isfinite(r.span->change_low) || !std::isfinite(r.span->change_high) ||
            !std::isfinite(r.span->shift) || r.span->change_low > r.span->change_high) {
          throw bad(fmt::format("{}: span record [{}, {}] shift {} is not a sweep's change range",
                                name, r.span->change_low, r.span->change_high, r.span->shift));
        }
      }
      if (r.iterations < 0 || r.deltas.size() != static_cast<std::size_t>(r.iterations)) {
        throw bad(fmt::format("{}: {} deltas for {} sweeps", name, r.deltas.size(), r.iterations));
      }
      for (double d : r.deltas) {
        if (!std::isfinite(d) || d < 0.0) throw bad(fmt::format("{}: a delta of {}", name, d));
      }
      // A theta is there after any sweep, and before the first for a warm start.
      if ((r.iterations > 0 || !r.theta_file.empty()) && !inside_checkpoint(r.theta_file)) {
        throw bad(fmt::format("{}: theta_file '{}' is not a file name inside the checkpoint", name,
                              r.theta_file));
      }
      records.push_back(std::move(r));
    }
    return records;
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

std::vector<CheckpointEntry> read_checkpoint(const std::filesystem::path& dir,
                                             const Problem& problem, const SolverOptions& options) {
  const std::string file = (dir / "checkpoint.json").string();
  std::vector<CheckpointEntry> entries;
  for (CheckpointRecord& r : read_checkpoint_record(dir, problem, options)) {
    CheckpointEntry e{r.variant, r.threads, {{}, r.iterations, std::move(r.deltas), r.span}};
    if (!r.theta_file.empty()) {
      const std::filesystem::path theta = dir / r.theta_file;
      NpyMatrix m;
      try {
        m = read_npy_rows(theta, problem.partition.size(), problem.actions.size(), 0,
                          problem.partition.size());
      } catch (const InputError& err) {
        throw InputError(fmt::format("checkpoint '{}': {}", file, err.what()));
      }
      require_finite(m, theta);
      if (detail::theta_hash(m.data) != r.theta_fnv1a) {
        throw InputError(
            fmt::format("checkpoint '{}': {}: '{}' does not match its checksum theta_fnv1a: it "
                        "was edited, damaged or swapped with another variant's",
                        file, to_string(r.variant), r.theta_file));
      }
      e.start.theta = std::move(m.data);
    }
    if (!r.order_file.empty()) {
      const std::filesystem::path order = dir / r.order_file;
      try {
        e.start.value_order = read_npy_vector<std::int32_t>(order);
      } catch (const IoError&) {
        throw;
      } catch (const std::exception& err) {
        throw InputError(fmt::format("checkpoint '{}': {}", file, err.what()));
      }
      if (order_hash(e.start.value_order) != r.order_fnv1a) {
        throw InputError(
            fmt::format("checkpoint '{}': {}: '{}' does not match its checksum order_fnv1a: it "
                        "was edited, damaged or swapped with another variant's",
                        file, to_string(r.variant), r.order_file));
      }
      try {
        check_visit_order(e.start.value_order, problem.partition.size());
      } catch (const std::invalid_argument& err) {
        throw InputError(fmt::format("checkpoint '{}': {}: '{}': {}", file, to_string(r.variant),
                                     r.order_file, err.what()));
      }
    }
    entries.push_back(std::move(e));
  }
  return entries;
}

}  // namespace fuzzyq

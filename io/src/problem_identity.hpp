// SPDX-License-Identifier: MIT
#pragma once

// What identifies a problem in saved solutions and tables: the model's name, parameters and
// definition, the partition (centers and periods) and the actions, with the names and units that
// readers need. Not the problem's own name, which is only a label.
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

#include "fuzzyq/problem.hpp"

namespace fuzzyq::detail {

[[nodiscard]] nlohmann::json problem_identity(const Problem& problem);

// Throws std::invalid_argument naming `file` and the first identifying field in which `doc`
// differs from `problem`.
void check_identity(const nlohmann::json& doc, const Problem& problem, const std::string& file);

// Reads and parses a JSON file; std::invalid_argument naming it when it cannot.
[[nodiscard]] nlohmann::json read_json_file(const std::string& file);

// The JSON object's text `extra` merged into doc; std::invalid_argument when it is not an object.
void merge_json(nlohmann::json& doc, std::string_view extra);

// FNV-1a, 64 bits, as 16 hex digits: of `bytes`, of a theta's doubles (their bytes in memory, as a
// .npy file holds them), and of a JSON document without its `key` field (nlohmann's dump is
// canonical: keys sorted, numbers printed to round-trip, so a document read back hashes the same).
// It detects damage and edits, not a forger who recomputes it.
[[nodiscard]] std::string fnv1a_hex(std::string_view bytes);
[[nodiscard]] std::string theta_hash(std::span<const double> theta);
[[nodiscard]] std::string content_hash(const nlohmann::json& doc, const std::string& key);

// Pretty-printed, written atomically.
void write_json_file(const std::string& file, const nlohmann::json& doc);

}  // namespace fuzzyq::detail

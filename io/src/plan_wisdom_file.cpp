// SPDX-License-Identifier: MIT
#include "fuzzyq/plan_wisdom_file.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <string>

#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/plan_wisdom.hpp"
#include "fuzzyq/text_file.hpp"
#include "fuzzyq/version.hpp"

namespace fuzzyq {

namespace {

PlanWisdom parse(const std::filesystem::path& file) {
  const std::string text = read_text_file(file, kMaxJsonFileBytes, "wisdom file");
  PlanWisdom w;
  try {
    const nlohmann::json doc = nlohmann::json::parse(text);
    if (doc.value("format", "") != kWisdomFormat ||
        doc.value("format_version", 0) != kWisdomFormatVersion) {
      throw InputError(fmt::format("'{}' is not a wisdom file of format {} version {}",
                                   file.string(), kWisdomFormat, kWisdomFormatVersion));
    }
    for (const auto& e : doc.at("entries")) {
      PlanWisdomEntry entry;
      entry.body = e.at("body").get<std::string>();
      if (entry.body != "rows" && entry.body != "split9" && entry.body != "cells") {
        throw InputError(
            fmt::format("wisdom file '{}': entry '{}' names the body '{}', not rows, "
                        "split9 or cells",
                        file.string(), e.at("key").get<std::string>(), entry.body));
      }
      for (const auto& t : e.at("measured")) {
        entry.measured.push_back(
            {t.at("body").get<std::string>(), t.at("seconds").get<std::vector<double>>()});
      }
      w[e.at("key").get<std::string>()] = std::move(entry);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("wisdom file '{}': {}", file.string(), e.what()));
  }
  return w;
}

}  // namespace

void read_plan_wisdom(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return;
  merge_plan_wisdom(parse(file));
}

void write_plan_wisdom(const std::filesystem::path& file) {
  std::error_code ec;
  PlanWisdom all = std::filesystem::exists(file, ec) ? parse(file) : PlanWisdom{};
  for (auto& [key, entry] : plan_wisdom()) all[key] = entry;
  nlohmann::json entries = nlohmann::json::array();
  for (const auto& [key, entry] : all) {
    nlohmann::json measured = nlohmann::json::array();
    for (const PlanTiming& t : entry.measured)
      measured.push_back({{"body", t.body}, {"seconds", t.seconds}});
    entries.push_back({{"key", key}, {"body", entry.body}, {"measured", measured}});
  }
  const nlohmann::json doc = {{"format", kWisdomFormat},
                              {"format_version", kWisdomFormatVersion},
                              {"library_version", version()},
                              {"entries", entries}};
  const std::string text = doc.dump(1) + "\n";
  write_file_atomically(file, [&](std::ostream& out) { out << text; });
}

}  // namespace fuzzyq

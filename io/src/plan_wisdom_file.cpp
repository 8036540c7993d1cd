// SPDX-License-Identifier: MIT
#include "fuzzyq/plan_wisdom_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/plan_wisdom.hpp"
#include "fuzzyq/solver_options.hpp"
#include "fuzzyq/text_file.hpp"
#include "fuzzyq/version.hpp"

namespace fuzzyq {

namespace {

// "rows, split9, cells": the bodies a plan may keep.
std::string body_names() {
  std::string out;
  for (const auto& o : kSweepOrders) {
    if (o.value == SweepOrder::automatic) continue;
    if (!out.empty()) out += ", ";
    out += o.name;
  }
  return out;
}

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
      const std::string key = e.at("key").get<std::string>();
      // A body is one of the sweep orders a plan runs (kSweepOrders, not auto).
      const auto check_body = [&](const std::string& body) {
        const auto order = value_named(kSweepOrders, body);
        if (!order || *order == SweepOrder::automatic) {
          throw InputError(fmt::format("wisdom file '{}': entry '{}' names the body '{}', not {}",
                                       file.string(), key, body, body_names()));
        }
      };
      PlanWisdomEntry entry;
      entry.body = e.at("body").get<std::string>();
      check_body(entry.body);
      for (const auto& t : e.at("measured")) {
        PlanTiming timing{t.at("body").get<std::string>(),
                          t.at("seconds").get<std::vector<double>>()};
        check_body(timing.body);
        for (double sec : timing.seconds) {
          if (!(sec > 0.0) || !std::isfinite(sec)) {
            throw InputError(fmt::format(
                "wisdom file '{}': entry '{}' times the body '{}' at {} s, not a positive number",
                file.string(), key, timing.body, sec));
          }
        }
        entry.measured.push_back(std::move(timing));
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

// SPDX-License-Identifier: MIT
#include "fuzzyq/plan_wisdom.hpp"

#include <fstream>
#include <mutex>
#include <utility>

namespace fuzzyq {

namespace {

std::mutex& wisdom_mutex() {
  static std::mutex m;
  return m;
}

PlanWisdom& store() {
  static PlanWisdom w;
  return w;
}

}  // namespace

PlanWisdom plan_wisdom() {
  const std::lock_guard lock(wisdom_mutex());
  return store();
}

void merge_plan_wisdom(const PlanWisdom& w) {
  const std::lock_guard lock(wisdom_mutex());
  for (const auto& [key, entry] : w) store()[key] = entry;
}

void clear_plan_wisdom() {
  const std::lock_guard lock(wisdom_mutex());
  store().clear();
}

std::optional<PlanWisdomEntry> recall_plan(const std::string& key) {
  const std::lock_guard lock(wisdom_mutex());
  const auto it = store().find(key);
  if (it == store().end()) return std::nullopt;
  return it->second;
}

void remember_plan(const std::string& key, PlanWisdomEntry entry) {
  const std::lock_guard lock(wisdom_mutex());
  store()[key] = std::move(entry);
}

std::string cpu_model_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) break;
      const auto first = line.find_first_not_of(" \t", colon + 1);
      return first == std::string::npos ? "unknown" : line.substr(first);
    }
  }
  return "unknown";
}

}  // namespace fuzzyq

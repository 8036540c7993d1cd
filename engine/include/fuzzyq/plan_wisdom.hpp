// SPDX-License-Identifier: MIT
#pragma once

// What the planner measured, kept so that the next solve of the same kind on the same machine
// skips the trials (as FFTW keeps its wisdom): per key, the body that won and the timings it won
// by. A key names the CPU (its model name and the kernels' target), the table's shape (layout,
// dimensions, actions, corner x action terms per row, rows to the power of two) and the threads,
// so a wisdom file carried to another machine or another shape is simply not used.
//
// The store is the process's own (thread-safe): PlanMode::automatic takes a body from it when it
// holds the key (decided_by "wisdom"), PlanMode::measure always measures and updates it, and
// PlanMode::estimate ignores it. Every body gives the same bits, so wisdom changes the speed and
// never the answer. read_plan_wisdom and write_plan_wisdom (fuzzyq/plan_wisdom_file.hpp) keep it
// in a file between processes.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fuzzyq/sweep_plan.hpp"

namespace fuzzyq {

struct PlanWisdomEntry {
  std::string body;                  // "rows", "split9" or "cells"
  std::vector<PlanTiming> measured;  // what it won by
};

using PlanWisdom = std::map<std::string, PlanWisdomEntry>;

// The process's wisdom, a copy; and the store replaced or merged (entries of `w` win).
[[nodiscard]] PlanWisdom plan_wisdom();
void merge_plan_wisdom(const PlanWisdom& w);
void clear_plan_wisdom();

// The planner's side: the entry for `key`, and a new one.
[[nodiscard]] std::optional<PlanWisdomEntry> recall_plan(const std::string& key);
void remember_plan(const std::string& key, PlanWisdomEntry entry);

// The CPU's model name (/proc/cpuinfo's first "model name"; "unknown" without one).
[[nodiscard]] std::string cpu_model_name();

}  // namespace fuzzyq

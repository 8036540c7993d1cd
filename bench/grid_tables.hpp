// SPDX-License-Identifier: MIT
#pragma once

// The navigation problem at the benchmark grid sizes, sampled once per process and built into each
// layout on first use, so that every benchmark of one size sweeps the very same table.
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq::bench {

// Grid index -> cx x cy x vx x vy counts. 0 is the paper's own 9 x 9 x 3 x 3 (its centers).
inline const std::vector<std::vector<std::size_t>> kGrids = {
    {9, 9, 3, 3}, {21, 21, 11, 11}, {41, 41, 21, 21}, {61, 61, 31, 31}};

inline std::string grid_name(std::size_t g) {
  const auto& c = kGrids[g];
  return std::to_string(c[0]) + "x" + std::to_string(c[1]) + "x" + std::to_string(c[2]) + "x" +
         std::to_string(c[3]);
}

inline Problem grid_problem(std::size_t g) {
  Problem p = navigation_uniform_problem();
  return g == 0 ? p : with_uniform_grid(std::move(p), kGrids[g]);
}

// One layout of one grid at a time stays in memory: the 61-grid CSR alone is about 7 GB.
inline const CompiledModel& grid_table(std::size_t g, Layout layout) {
  static std::mutex mutex;
  static std::size_t samples_grid = ~std::size_t{0};
  static std::unique_ptr<ModelSamples> samples;
  static std::pair<std::size_t, Layout> built_key{~std::size_t{0}, Layout::csr};
  static std::unique_ptr<CompiledModel> built;
  const std::lock_guard lock(mutex);
  if (built && built_key == std::make_pair(g, layout)) return *built;
  built.reset();
  const Problem p = grid_problem(g);
  if (samples_grid != g) {
    samples.reset();
    samples = std::make_unique<ModelSamples>(sample_model(p));
    samples_grid = g;
  }
  switch (layout) {
    case Layout::csr:
      built = std::make_unique<CompiledModel>(build_csr<double>(*samples, p.partition));
      break;
    case Layout::csr_float:
      built = std::make_unique<CompiledModel>(build_csr<float>(*samples, p.partition));
      break;
    case Layout::stencil:
      built = std::make_unique<CompiledModel>(build_stencil(*samples, p.partition));
      break;
  }
  built_key = {g, layout};
  return *built;
}

}  // namespace fuzzyq::bench

// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string_view>
#include <vector>

namespace fuzzyq::kernels {

// The instruction sets the kernels are compiled for. One library holds a copy of every sweep per
// target and runs the best one the CPU has (kernels/src/target.hpp says how), so a plain build is
// as fast as one for the machine's own CPU. Every target with FMA (avx2, avx512) gives the same
// bits; the baseline, on x86-64 without -march, rounds each multiply and add apart (madd.hpp).
//   baseline  what the compiler's flags give (SSE2 on x86-64 without -march); beside the other
//             two, the general bodies only (no split9: theta_layout.hpp's split9_sweeps_built())
//   avx2      AVX2 and FMA: 4 lanes, the broadcasts folded into FMAs
//   avx512    AVX-512 F, DQ, VL and BW: 8 lanes, masked scatters
enum class CpuTarget { baseline = 0, avx2 = 1, avx512 = 2 };

[[nodiscard]] std::string_view cpu_target_name(CpuTarget target) noexcept;
// "baseline", "avx2" or "avx512"; nothing for any other text.
[[nodiscard]] std::optional<CpuTarget> parse_cpu_target(std::string_view text) noexcept;

// The targets this build holds, and those of them this CPU (and its operating system) can run,
// in ascending order; the baseline is always among both.
[[nodiscard]] std::vector<CpuTarget> compiled_cpu_targets();
[[nodiscard]] std::vector<CpuTarget> runnable_cpu_targets();

// The target every kernel call runs: the best runnable one, capped by the environment variable
// FUZZYQ_CPU when it is set (FUZZYQ_CPU=avx2 runs the AVX2 copy on an AVX-512 machine; a cap
// above what the CPU has changes nothing). std::invalid_argument, naming the variable and the
// accepted values, when FUZZYQ_CPU holds anything else.
[[nodiscard]] CpuTarget active_cpu_target();
// Makes `target` the active one, for tests and benchmarks that run every copy; returns the one
// active before. std::invalid_argument when this build or CPU cannot run it. Not to be called
// while another thread is inside a kernel.
CpuTarget set_active_cpu_target(CpuTarget target);

}  // namespace fuzzyq::kernels

// SPDX-License-Identifier: MIT
#pragma once

// Two probes of this machine's limits, run in the same binary as the sweeps so that every sweep
// figure can be read as a fraction of them:
//  - peak FMA: independent chains of 8-lane fused multiply-adds in registers, per thread;
//  - STREAM-like triad a[i] = b[i] + s * c[i] over arrays far larger than the caches.
#include <cstddef>

namespace fuzzyq::bench {

// Lane-FMAs per second (one lane FMA = 2 flops) of `threads` threads.
double measure_peak_fma(int threads);

// Bytes per second (reads + writes) of the triad on `threads` threads over `bytes` per array.
double measure_triad_bandwidth(int threads, std::size_t bytes = std::size_t{512} << 20);

}  // namespace fuzzyq::bench

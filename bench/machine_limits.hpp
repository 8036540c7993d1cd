// SPDX-License-Identifier: MIT
#pragma once

// Probes of this machine's limits, run in the same binary as the sweeps so that every sweep
// figure can be read as a fraction of them:
//  - peak FMA: independent chains of fused multiply-adds in registers (8 lanes with AVX-512, 4
//    with AVX2: the copy of the CPU target the kernels run), per thread;
//  - STREAM-like triad a[i] = b[i] + s * c[i] over arrays far larger than the caches;
//  - L1 loads: 8-lane loads from a buffer in L1;
//  - the row floor: what the split9 Jacobi row costs when it does nothing but its corner work.
#include <cstddef>

namespace fuzzyq::bench {

// Lane-FMAs per second (one lane FMA = 2 flops) of `threads` threads.
double measure_peak_fma(int threads);

// Bytes per second (reads + writes) of the triad on `threads` threads over `bytes` per array.
double measure_triad_bandwidth(int threads, std::size_t bytes = std::size_t{512} << 20);

// Bytes per second per thread that 8-lane loads (each added into one of 8 accumulators) stream from
// a 16 KB buffer in L1, on `threads` threads at once: the load side of the row floor below.
double measure_l1_load_bandwidth(int threads);

// How the row-floor skeleton forms a row's sum over its corners' lines (actions 0-7).
enum class FloorForm {
  broadcast,   // each line times its weight broadcast: the kept body's form
  tree,        // one dimension at a time, a + f (b - a), 4 broadcasts a row: sessions 1-2's form
  lines_only,  // the lines' plain sum without weights: less than any body must do
};

// Nanoseconds per row (the best of 5 sweeps of 741,321 states x 8 rows) of a skeleton split9 Jacobi
// sweep (kernels/src/stencil_split9.hpp) that keeps only the work no row body can avoid, everything
// in L1: per row, `corners` 64-byte theta lines (actions 0-7) summed as `form` says; with
// `action8`, the corners' action-8 values as corners / 8 pre-gathered vectors times their weight
// vectors; rows reduced 8 at a time by the body's transpositions (max over actions, action-8 sums),
// one 64-byte store per 8 rows. Nothing else: no table is read (weights and corner lines come from
// small rings already in L1), no weights are computed, no addresses, no row 8, no terminal rows.
// The tree form always has 16 corners and action 8; lines_only has 16 corners and no action 8.
// docs/PERFORMANCE.md, session 4.
double measure_row_floor(int threads, int corners, bool action8,
                         FloorForm form = FloorForm::broadcast);

}  // namespace fuzzyq::bench

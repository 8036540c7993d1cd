// SPDX-License-Identifier: MIT
#pragma once

// What a solve decided about how to sweep, and why: the record of its plan (as FFTW's planner
// records its choice). A Jacobi variant over a stencil table has up to three bodies to choose
// from: the row order over row-major theta, the row order over split9 theta (9 actions) and the
// cell order (SweepOrder). All compute every row exactly as the reference twin does, so the choice
// changes the speed and never a bit of theta. The planner makes it once per solve, on the machine
// it runs on:
//  - an explicit SweepOrder (rows, split9, cells) is taken as it is;
//  - PlanMode::estimate takes a rule from the table's shape and the instruction set the kernels
//    were built for, without timing anything;
//  - PlanMode::measure times the candidates on the real table: from the solve's sweep 2 on, each
//    body in turn (they are real iterations, since every body gives the same bits), the close ones
//    twice, and the fastest runs the rest;
//  - PlanMode::automatic measures when the solve is long enough for the trials to cost under 3% of
//    it (estimated from its first sweep's delta), and estimates otherwise.
// The other variants (Gauss-Seidel, block Gauss-Seidel) and CSR tables have one body each.

#include <string>
#include <vector>

namespace fuzzyq {

// The seconds of the sweeps a candidate body was timed on, in the order they ran.
struct PlanTiming {
  std::string body;  // "rows", "split9" or "cells"
  std::vector<double> seconds;
};

struct SweepPlan {
  // The CPU target whose copy of the kernels ran the sweeps (fuzzyq/kernels/cpu_target.hpp):
  // "avx512", "avx2" or "baseline".
  std::string cpu_target;
  std::string body;    // the body that ran the sweeps: "rows", "split9", "cells", "gauss-seidel"...
  std::string layout;  // theta's layout during the sweeps: "row-major" or "split9"
  // How the body was chosen: "only" (one candidate), "option" (SolverOptions::sweep_order),
  // "estimate" (the shape rule) or "measure" (timed); `why` says more in words.
  std::string decided_by;
  std::string why;
  std::vector<PlanTiming> measured;  // when decided_by is "measure": every candidate timed
};

// The name of the CPU target the kernels run on this machine: the best one the library holds and
// the CPU has, capped by the environment variable FUZZYQ_CPU. InputError when FUZZYQ_CPU names
// no target.
[[nodiscard]] std::string kernels_cpu_target();

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

// GNU Octave's ode45, transcribed so that its next states are reproduced to the last bit: the
// Dormand-Prince 5(4) pair with local extrapolation, Octave's starting step (Hairer's), its error
// norm (AbsRel_norm, with norm_control), its step rule (factors 0.8 to 1.5, 0.38^(1/6)), the time
// summed by Kahan's method, and at requested output times the quartic Hermite interpolant. Every
// operation is in Octave's order, its matrix-vector products in the reference BLAS's (column by
// column, accumulated from zero), its powers as Octave takes them. A toolbox model integrated by
// ode45 under Octave can so be written as a problem file or a numpy model and give the toolbox's
// transitions exactly (docs/PROBLEM_FILES.md says how this was checked, against Octave 7.3).
//
// The source is compiled with -ffp-contract=off: a fused multiply-add would round differently.
#include <cstddef>
#include <functional>
#include <optional>
#include <span>

namespace fuzzyq {

struct Ode45Options {
  double rel_tol = 1e-3;  // odeset's RelTol and AbsTol defaults
  double abs_tol = 1e-6;
  std::optional<double> max_step;      // MaxStep; default a tenth of the interval
  std::optional<double> initial_step;  // InitialStep; default Octave's starting_stepsize
  bool norm_control = false;           // NormControl: the 2-norm of the error instead of the max
  // The times asked for: linspace(0, ts, outputs + 1). 1 is ode45(f, [0, ts], x0), whose last row
  // is the state at the last step; more put the last output on the step's interpolant, as
  // ode45(f, linspace(0, ts, outputs + 1), x0) does. Either way the state at ts is returned.
  std::size_t outputs = 1;
};

// Throws std::invalid_argument naming the setting that is out of range (tolerances as the other
// integrators bound them, positive steps, 1 to 1000 outputs).
void validate(const Ode45Options& options);

// The right-hand side over a batch: dx[q, :] = f(x[q, :]) for rows.size() rows of x.size() /
// rows.size() components each, packed row after row; rows[q] is the index of row q among those
// ode45 was given (so that a right-hand side with inputs per row, an action, finds them).
using BatchRhs = std::function<void(std::span<const double> x, std::span<double> dx,
                                    std::span<const std::size_t> rows)>;

// Integrates x' = f(x) over [0, ts] from each of the rows of `x` (rows x dims, packed), in place.
// Every row takes its own steps, exactly as one call of Octave's ode45 from that row would; the
// rows are only batched into the calls of f (each call holds the rows at the same stage). A row
// that Octave would give up on (5,000 rejected steps in a row, a step below eps, or more than
// 10^6 steps) is a NumericalFailure naming its start.
void ode45(const BatchRhs& f, std::span<double> x, std::size_t dims, double ts,
           const Ode45Options& options = {});

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#pragma once

// The integrators models share for one sample interval of a continuous-time system x' = f(x, u)
// (u held constant): the toolbox's fixed-step Runge-Kutta 4 and the adaptive Dormand-Prince 5(4)
// of MATLAB's ode45. A model supplies the right-hand side; nothing here knows a model.
#include <algorithm>
#include <array>
#include <boost/numeric/odeint/integrate/integrate_adaptive.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <boost/numeric/odeint/util/odeint_error.hpp>
#include <cassert>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "fuzzyq/errors.hpp"

namespace fuzzyq {

// The largest state the span form of runge_kutta4 takes (its stages live on the stack).
inline constexpr std::size_t kMaxIntegratorDim = 16;

// Bounds on what a model may ask of the integrators, so that a setting cannot make one step run
// for minutes: at most 100,000 Runge-Kutta 4 steps per sample time (an accuracy no problem of
// this kind needs; an adaptive integrator is the tool for stiff dynamics), and Dormand-Prince
// tolerances no finer than double precision can honour: a relative tolerance of at least 100
// machine epsilons (MATLAB's ode45 raises a finer one to that), an absolute one of at least 1e-15.
inline constexpr std::size_t kMaxRk4Substeps = 100000;
inline constexpr double kMinRelTol = 100 * 2.220446049250313e-16;
inline constexpr double kMinAbsTol = 1e-15;

// Classical Runge-Kutta 4 over one sample time ts in `substeps` steps of h = ts / substeps:
//   f1 = f(x), f2 = f(x + h/2 f1), f3 = f(x + h/2 f2), f4 = f(x + h f3),
//   x += h/6 (f1 + 2 f2 + 2 f3 + f4),
// each operation in that order, as the toolbox's problems write it, so that their transitions are
// reproduced to rounding. f(x, dx) writes the derivative at x (spans of x.size()).
template <class Rhs>
void runge_kutta4(const Rhs& f, std::span<double> x, double ts, std::size_t substeps) {
  const std::size_t n = x.size();
  assert(n <= kMaxIntegratorDim && substeps >= 1);
  std::array<double, kMaxIntegratorDim> f1{}, f2{}, f3{}, f4{}, y{};
  const std::span<double> k1(f1.data(), n), k2(f2.data(), n), k3(f3.data(), n), k4(f4.data(), n),
      tmp(y.data(), n);
  const double h = ts / static_cast<double>(substeps);
  for (std::size_t s = 0; s < substeps; ++s) {
    f(std::span<const double>(x), k1);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + h / 2 * k1[i];
    f(std::span<const double>(tmp), k2);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + h / 2 * k2[i];
    f(std::span<const double>(tmp), k3);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + h * k3[i];
    f(std::span<const double>(tmp), k4);
    for (std::size_t i = 0; i < n; ++i)
      x[i] = x[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
}

// Adaptive Dormand-Prince 5(4) (Boost.Odeint's controlled runge_kutta_dopri5) over [0, ts] with
// the given tolerances; the first trial step is the whole interval and the controller shrinks it
// until the error estimate passes. rhs(s, ds, t) as Odeint calls it.
template <std::size_t N, class Rhs>
void dormand_prince(const Rhs& rhs, std::array<double, N>& x, double ts, double rel_tol,
                    double abs_tol) {
  namespace odeint = boost::numeric::odeint;
  auto stepper = odeint::make_controlled(abs_tol, rel_tol,
                                         odeint::runge_kutta_dopri5<std::array<double, N>>());
  odeint::integrate_adaptive(stepper, rhs, x, 0.0, ts, ts);
}

// The same for a state whose size is known only at run time: f(x, dx) as runge_kutta4 takes it.
// The stepper works on exactly x.size() components. (Over a fixed array larger than the state,
// the components past it would enter the error estimate uninitialised, or as 0 / abs_tol, and the
// controller would shrink the step for nothing: 10^5 times the right-hand-side calls.)
// When the controller cannot meet the tolerances (Odeint gives up after 500 rejected steps), a
// NumericalFailure names the start and the tolerances.
template <class Rhs>
void dormand_prince(const Rhs& f, std::span<double> x, double ts, double rel_tol, double abs_tol) {
  namespace odeint = boost::numeric::odeint;
  using State = std::vector<double>;
  State y(x.begin(), x.end());
  auto stepper = odeint::make_controlled(abs_tol, rel_tol, odeint::runge_kutta_dopri5<State>());
  try {
    odeint::integrate_adaptive(
        stepper,
        [&](const State& s, State& ds, double) {
          ds.resize(s.size());
          f(std::span<const double>(s), std::span<double>(ds));
        },
        y, 0.0, ts, ts);
  } catch (const odeint::odeint_error& e) {
    std::string start;
    for (double v : x) start += (start.empty() ? "" : ", ") + std::to_string(v);
    throw NumericalFailure("Dormand-Prince could not integrate " + std::to_string(ts) +
                           " s from [" + start + "] within rel_tol " + std::to_string(rel_tol) +
                           " and abs_tol " + std::to_string(abs_tol) + ": " + e.what() +
                           " (the dynamics may be stiff or blow up there; loosen the tolerances "
                           "or shorten the sample time)");
  }
  std::copy(y.begin(), y.end(), x.begin());
}

}  // namespace fuzzyq

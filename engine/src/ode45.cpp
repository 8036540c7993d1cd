// SPDX-License-Identifier: MIT
// Octave 7's ode45 (scripts/ode/ode45.m and its private integrate_adaptive.m,
// runge_kutta_45_dorpri.m, starting_stepsize.m, AbsRel_norm.m, kahan.m and
// runge_kutta_interpolate.m), one line of theirs to a few of these, in their order of operations.
#include "fuzzyq/ode45.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/integrators.hpp"
#include "fuzzyq/partition.hpp"

namespace fuzzyq {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kMaxRejects = 5000;           // integrate_adaptive's own limit
constexpr std::size_t kMaxSteps = 1000000;  // ours: a bound on one integration's work
constexpr std::size_t kStages = 7;
constexpr int kOrder = 5;

// runge_kutta_45_dorpri's tableau, each entry the division Octave's parser makes of it.
constexpr double kA[6][6] = {
    {0, 0, 0, 0, 0, 0},
    {1.0 / 5, 0, 0, 0, 0, 0},
    {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
    {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0}};
constexpr double kC[6] = {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84};
constexpr double kCPrime[7] = {
    5179.0 / 57600, 0, 7571.0 / 16695, 393.0 / 640, -92097.0 / 339200, 187.0 / 2100, 1.0 / 40};
// hermite_quartic_interpolation's coefficients of the midpoint.
constexpr double kUHalf[7] = {6025192743.0 / 30085553152.0,     0,
                              51252292925.0 / 65400821598.0,    -2691868925.0 / 45128329728.0,
                              187940372067.0 / 1594534317056.0, -1776094331.0 / 19743644256.0,
                              11237099.0 / 235043384.0};

// Octave's eps(x): the spacing of doubles at |x|, the least subnormal at 0.
double eps_of(double x) {
  const double a = std::abs(x);
  if (a == 0.0 || !std::isfinite(a)) return std::numeric_limits<double>::denorm_min();
  int e = 0;
  (void)std::frexp(a, &e);  // a = m 2^e, m in [0.5, 1)
  return std::max(std::ldexp(1.0, e - 53), std::numeric_limits<double>::denorm_min());
}

// Octave's integer powers of a scalar: s^2 and s^3 as products, s^4 by pow.
double sq(double s) { return s * s; }
double cube(double s) { return s * s * s; }
double quart(double s) { return std::pow(s, 4.0); }

// AbsRel_norm(x, x_old, AbsTol, RelTol, normcontrol, y).
double abs_rel_norm(std::span<const double> x, std::span<const double> x_old,
                    std::span<const double> y, const Ode45Options& o) {
  const std::size_t n = x.size();
  if (o.norm_control) {
    double sx = 0.0, so = 0.0, sd = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      sx += x[i] * x[i];
      so += x_old[i] * x_old[i];
      const double d = x[i] - y[i];
      sd += d * d;
    }
    const double sc = std::max(o.abs_tol, o.rel_tol * std::max(std::sqrt(sx), std::sqrt(so)));
    return std::sqrt(sd) / sc;
  }
  double out = -std::numeric_limits<double>::infinity();
  bool any = false;
  for (std::size_t i = 0; i < n; ++i) {
    const double sc = std::max(o.abs_tol, o.rel_tol * std::max(std::abs(x[i]), std::abs(x_old[i])));
    const double v = std::abs(x[i] - y[i]) / sc;
    if (std::isnan(v)) continue;  // Octave's max skips NaN
    out = any ? std::max(out, v) : v;
    any = true;
  }
  return any ? out : std::numeric_limits<double>::quiet_NaN();
}

// One integration's bookkeeping (integrate_adaptive's locals).
struct Row {
  double t_old = 0.0, comp = 0.0, dt = 0.0, t_new = 0.0;
  double t_last = 0.0;   // t(end): the last output time recorded
  std::size_t iout = 0;  // the last output index caught (0-based into tspan)
  bool have_k = false;   // k_vals from the last accepted step (FSAL)
  bool done = false;
  int rejects = 0;
  std::size_t steps = 0;
};

}  // namespace

void validate(const Ode45Options& o) {
  if (!(o.rel_tol >= kMinRelTol) || !(o.abs_tol >= kMinAbsTol) || !std::isfinite(o.rel_tol) ||
      !std::isfinite(o.abs_tol)) {
    throw std::invalid_argument(fmt::format(
        "ode45: rel_tol = {} and abs_tol = {} must be finite and at least {:.3g} and {:.0e}",
        o.rel_tol, o.abs_tol, kMinRelTol, kMinAbsTol));
  }
  for (const auto& [name, v] :
       {std::pair{"max_step", o.max_step}, std::pair{"initial_step", o.initial_step}}) {
    if (v && !(*v > 0.0 && std::isfinite(*v))) {
      throw std::invalid_argument(fmt::format("ode45: {} = {} must be a positive time", name, *v));
    }
  }
  if (o.outputs < 1 || o.outputs > 1000) {
    throw std::invalid_argument(fmt::format("ode45: outputs = {} is outside [1, 1000]", o.outputs));
  }
}

void ode45(const BatchRhs& f, std::span<double> x, std::size_t dims, double ts,
           const Ode45Options& o) {
  validate(o);
  if (dims == 0 || x.size() % dims != 0) {
    throw std::invalid_argument(
        fmt::format("ode45: {} values are not rows of {} components", x.size(), dims));
  }
  if (!(ts > 0.0) || !std::isfinite(ts)) {
    throw std::invalid_argument(fmt::format("ode45: the interval {} must be positive", ts));
  }
  const std::size_t rows = x.size() / dims, d = dims;
  if (rows == 0) return;
  const std::vector<double> tspan = linspace(0.0, ts, o.outputs + 1);
  const bool fixed_times = tspan.size() > 2;
  const double t_end = tspan.back();
  const double max_step = o.max_step.value_or(0.1 * std::abs(t_end - tspan.front()));

  // Per row: the state at the last accepted step, the stages (7 columns of d), the step's result,
  // its error estimate, and what is returned.
  const std::vector<double> start(x.begin(), x.end());
  std::vector<double> x_old(start), k(rows * kStages * d), kn(rows * kStages * d), x_new(rows * d),
      x_est(rows * d);
  std::vector<Row> row(rows);
  const auto col = [&](std::vector<double>& m, std::size_t r, std::size_t c) {
    return std::span<double>(m.data() + (r * kStages + c) * d, d);
  };
  const auto of = [d](std::vector<double>& v, std::size_t r) {
    return std::span<double>(v.data() + r * d, d);
  };

  // f over the rows listed, from in(r) into out(r): one call, packed.
  std::vector<double> packed_in, packed_out;
  const auto call = [&](const std::vector<std::size_t>& which, auto&& in, auto&& out) {
    if (which.empty()) return;
    packed_in.resize(which.size() * d);
    packed_out.assign(which.size() * d, 0.0);
    for (std::size_t q = 0; q < which.size(); ++q) {
      const std::span<const double> v = in(which[q]);
      std::copy(v.begin(), v.end(), packed_in.begin() + static_cast<std::ptrdiff_t>(q * d));
    }
    f(packed_in, packed_out, which);
    for (std::size_t q = 0; q < which.size(); ++q) {
      const std::span<double> v = out(which[q]);
      std::copy_n(packed_out.begin() + static_cast<std::ptrdiff_t>(q * d), d, v.begin());
    }
  };
  const auto failure = [&](std::size_t r, const std::string& why) {
    return NumericalFailure(fmt::format(
        "ode45 could not integrate {} s from [{}] within rel_tol {} and abs_tol {}: {} (the "
        "dynamics may be stiff or blow up there; loosen the tolerances or shorten the sample time)",
        ts, fmt::join(std::span<const double>(start.data() + r * d, d), ", "), o.rel_tol, o.abs_tol,
        why));
  };

  std::vector<std::size_t> all(rows);
  for (std::size_t r = 0; r < rows; ++r) all[r] = r;

  // ode45.m: InitialStep from starting_stepsize(order, f, t0, x0, AbsTol, RelTol, normcontrol).
  std::vector<double> h(rows, o.initial_step.value_or(0.0));
  if (!o.initial_step) {
    std::vector<double> y(rows * d), x1(rows * d), yh(rows * d), zero(d, 0.0), diff(d);
    call(
        all, [&](std::size_t r) { return of(x_old, r); }, [&](std::size_t r) { return of(y, r); });
    std::vector<double> d1(rows), h0(rows);
    for (std::size_t r = 0; r < rows; ++r) {
      const double d0 = abs_rel_norm(of(x_old, r), of(x_old, r), zero, o);
      d1[r] = abs_rel_norm(of(y, r), of(y, r), zero, o);
      h0[r] = (d0 < 1e-5 || d1[r] < 1e-5) ? 1e-6 : .01 * (d0 / d1[r]);
      for (std::size_t i = 0; i < d; ++i) x1[r * d + i] = x_old[r * d + i] + h0[r] * y[r * d + i];
    }
    call(
        all, [&](std::size_t r) { return of(x1, r); }, [&](std::size_t r) { return of(yh, r); });
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t i = 0; i < d; ++i) diff[i] = yh[r * d + i] - y[r * d + i];
      const double d2 = (1 / h0[r]) * abs_rel_norm(diff, diff, zero, o);
      const double h1 = std::max(d1[r], d2) <= 1e-15
                            ? std::max(1e-6, h0[r] * 1e-3)
                            : std::pow(1e-2 / std::max(d1[r], d2), 1.0 / (kOrder + 1));
      h[r] = std::min(100 * h0[r], h1);
    }
  }
  // integrate_adaptive: the first step, and its constants.
  const double facmin = 0.8, facmax = 1.5;
  const double fac = std::pow(0.38, 1.0 / (kOrder + 1));
  for (std::size_t r = 0; r < rows; ++r) {
    row[r].t_old = tspan.front();
    row[r].t_last = tspan.front();
    row[r].dt = std::min(std::abs(h[r]), max_step);
    row[r].done = !(row[r].t_old < t_end);
  }

  std::vector<std::size_t> active, fresh;
  std::vector<double> stage(rows * d);
  for (;;) {
    active.clear();
    fresh.clear();
    for (std::size_t r = 0; r < rows; ++r) {
      if (row[r].done) continue;
      active.push_back(r);
      if (!row[r].have_k) fresh.push_back(r);
      // kahan(t_old, comp, dt)
      Row& w = row[r];
      const double y = w.dt - w.comp;
      const double t = w.t_old + y;
      w.comp = (t - w.t_old) - y;
      w.t_new = t;
      if (++w.steps > kMaxSteps) {
        throw failure(r, fmt::format("more than {} steps", kMaxSteps));
      }
    }
    if (active.empty()) break;

    // runge_kutta_45_dorpri(f, t_old, x_old, dt, options, k_vals, t_new): k(:,1) from the last
    // step's k(:,7) (first same as last), else f(x_old).
    for (std::size_t r : active) {
      if (row[r].have_k) {
        const std::span<double> last = col(k, r, kStages - 1);
        std::copy(last.begin(), last.end(), col(kn, r, 0).begin());
      }
    }
    call(
        fresh, [&](std::size_t r) { return of(x_old, r); },
        [&](std::size_t r) { return col(kn, r, 0); });
    for (std::size_t s = 1; s < 6; ++s) {
      for (std::size_t r : active) {
        // x + k(:,1:s) * aa(s+1, 1:s).': the product as dgemv forms it, from zero, column by
        // column; aa = dt * a.
        const double dt = row[r].dt;
        for (std::size_t i = 0; i < d; ++i) {
          double acc = 0.0;
          for (std::size_t j = 0; j < s; ++j)
            acc = acc + (dt * kA[s][j]) * kn[(r * kStages + j) * d + i];
          stage[r * d + i] = x_old[r * d + i] + acc;
        }
      }
      call(
          active, [&](std::size_t r) { return of(stage, r); },
          [&](std::size_t r) { return col(kn, r, s); });
    }
    for (std::size_t r : active) {
      const double dt = row[r].dt;
      for (std::size_t i = 0; i < d; ++i) {
        double acc = 0.0;
        for (std::size_t j = 0; j < 6; ++j)
          acc = acc + (dt * kC[j]) * kn[(r * kStages + j) * d + i];
        x_new[r * d + i] = x_old[r * d + i] + acc;
      }
    }
    call(
        active, [&](std::size_t r) { return of(x_new, r); },
        [&](std::size_t r) { return col(kn, r, 6); });
    for (std::size_t r : active) {
      const double dt = row[r].dt;
      for (std::size_t i = 0; i < d; ++i) {
        double acc = 0.0;
        for (std::size_t j = 0; j < kStages; ++j)
          acc = acc + (dt * kCPrime[j]) * kn[(r * kStages + j) * d + i];
        x_est[r * d + i] = x_old[r * d + i] + acc;
      }
    }

    // The rest of integrate_adaptive's loop body, row by row.
    for (std::size_t r : active) {
      Row& w = row[r];
      double err = abs_rel_norm(of(x_new, r), of(x_old, r), of(x_est, r), o);
      if (err <= 1) {
        w.rejects = 0;
        if (fixed_times) {
          // The output times in (t_old, t_new], from the interpolant of this step.
          for (std::size_t q = w.iout + 1; q < tspan.size(); ++q) {
            if (!(tspan[q] > w.t_old && tspan[q] <= w.t_new)) continue;
            const double dt = w.t_new - w.t_old;  // hermite_quartic_interpolation's own dt
            const double s = (tspan[q] - w.t_old) / dt;
            const double p1 = 1 - 11 * sq(s) + 18 * cube(s) - 8 * quart(s);
            const double p2 = s - 4 * sq(s) + 5 * cube(s) - 2 * quart(s);
            const double p3 = 16 * sq(s) - 32 * cube(s) + 16 * quart(s);
            const double p4 = -5 * sq(s) + 14 * cube(s) - 8 * quart(s);
            const double p5 = sq(s) - 3 * cube(s) + 2 * quart(s);
            for (std::size_t i = 0; i < d; ++i) {
              double acc = 0.0;
              for (std::size_t j = 0; j < kStages; ++j)
                acc = acc + kUHalf[j] * kn[(r * kStages + j) * d + i];
              const double u_half = x_old[r * d + i] + ((1.0 / 2) * dt) * acc;
              x[r * d + i] = p1 * x_old[r * d + i] + p2 * (dt * kn[(r * kStages) * d + i]) +
                             p3 * u_half + p4 * x_new[r * d + i] +
                             p5 * (dt * kn[(r * kStages + 6) * d + i]);
            }
            w.iout = q;
            w.t_last = tspan[q];
          }
        } else {
          std::copy_n(x_new.begin() + static_cast<std::ptrdiff_t>(r * d), d,
                      x.begin() + static_cast<std::ptrdiff_t>(r * d));
          w.t_last = w.t_new;
        }
        w.t_old = w.t_new;
        std::copy_n(x_new.begin() + static_cast<std::ptrdiff_t>(r * d), d,
                    x_old.begin() + static_cast<std::ptrdiff_t>(r * d));
        std::copy_n(kn.begin() + static_cast<std::ptrdiff_t>(r * kStages * d), kStages * d,
                    k.begin() + static_cast<std::ptrdiff_t>(r * kStages * d));
        w.have_k = true;
      } else if (++w.rejects >= kMaxRejects) {
        throw failure(r, fmt::format("{} rejected steps in a row at t = {}", kMaxRejects, w.t_old));
      }
      err += kEps;
      w.dt = w.dt * std::min(facmax, std::max(facmin, fac * std::pow(1 / err, 1.0 / (kOrder + 1))));
      w.dt = std::min(std::abs(w.dt), max_step);
      if (!(std::abs(w.dt) > eps_of(w.t_last))) {  // Octave breaks here, and warns if short
        w.done = true;
        continue;
      }
      w.dt = std::min(std::abs(w.dt), std::abs(t_end - w.t_old));
      w.done = !(w.t_old < t_end);
    }
  }
  // Octave returns what it reached, with a warning. The last step's time may fall short of ts by
  // the rounding of the time sum, and Octave's state there is the answer; anything shorter (or an
  // output time never reached) is a failure, not a next state.
  for (std::size_t r = 0; r < rows; ++r) {
    const double reached = row[r].t_last;
    if (fixed_times ? reached < t_end : reached < t_end - 4 * eps_of(t_end)) {
      throw failure(r, fmt::format("the step fell below eps at t = {}", reached));
    }
  }
}

}  // namespace fuzzyq

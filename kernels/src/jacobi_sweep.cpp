// SPDX-License-Identifier: MIT
#include "fuzzyq/kernels/jacobi_sweep.hpp"

#include <stdexcept>

#include "simd9.hpp"
#include "stencil_split9.hpp"
#include "sweep_drivers.hpp"

namespace fuzzyq::kernels {

namespace {
template <class W>
double jacobi_csr(const CsrViewOf<W>& t, std::size_t actions, double gamma,
                  std::span<const double> theta, std::span<double> next) {
  return detail::with_actions(actions, [&]<std::size_t M>() {
    return detail::jacobi_rows(t.rows(), actions, theta, next,
                               [&](const double* th, std::size_t r, double* acc) {
                                 if constexpr (M == 9) {
                                   (void)acc;
                                   return detail::csr_row9<detail::Acc9>(t, gamma, th, r);
                                 } else {
                                   return detail::csr_row<M>(t, actions, gamma, th, r, acc);
                                 }
                               });
  });
}
}  // namespace

double jacobi_sweep(const CsrView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next) {
  return jacobi_csr(t, actions, gamma, theta, next);
}

double jacobi_sweep(const CsrViewFloat& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next) {
  return jacobi_csr(t, actions, gamma, theta, next);
}

double jacobi_sweep(const StencilView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, ThetaLayout layout) {
  if (layout == ThetaLayout::split9) {
    if (preferred_theta_layout(t, actions) != ThetaLayout::split9) {
      throw std::invalid_argument("jacobi_sweep: split9 needs 9 actions and 3 to 8 dimensions");
    }
    const std::size_t states = t.rows() / 9;
    return detail::with_dims(t.dims, [&]<std::size_t D>() {
      if constexpr (D < 3) {
        return 0.0;  // excluded above
      } else {
        detail::StencilSplit9<D> body(t, states);
        body.set_gamma(gamma);
        return detail::jacobi_states9(states, theta, next,
                                      [&](const double* th, std::size_t r) { return body(th, r); });
      }
    });
  }
  return detail::with_dims(t.dims, [&]<std::size_t D>() {
    return detail::with_actions(actions, [&]<std::size_t M>() {
      return detail::jacobi_rows(
          t.rows(), actions, theta, next, [&](const double* th, std::size_t r, double* acc) {
            if constexpr (M == 9) {
              (void)acc;
              return detail::stencil_row9<detail::Acc9, D>(t, gamma, th, r);
            } else {
              return detail::stencil_row<D, M>(t, actions, gamma, th, r, acc);
            }
          });
    });
  });
}

}  // namespace fuzzyq::kernels

// SPDX-License-Identifier: MIT
#include "fuzzyq/kernels/jacobi_sweep.hpp"

#include "simd9.hpp"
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
                    std::span<const double> theta, std::span<double> next) {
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

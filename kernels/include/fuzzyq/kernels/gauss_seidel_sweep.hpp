// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <span>

#include "fuzzyq/kernels/csr_view.hpp"
#include "fuzzyq/kernels/stencil_view.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"

namespace fuzzyq::kernels {

// One sweep of serial fuzzy Q-iteration (the paper's Algorithm 2): the rows are updated in place in
// index order, so each row sees the values already updated in this sweep, including the
// lower-numbered actions of its own state. Returns the largest |change| of any entry, which is
// ||theta_tau - theta_tau-1||_inf because every entry changes exactly once per sweep.
double gauss_seidel_sweep(const CsrView& table, std::size_t actions, double gamma,
                          std::span<double> theta);
double gauss_seidel_sweep(const CsrViewFloat& table, std::size_t actions, double gamma,
                          std::span<double> theta);
double gauss_seidel_sweep(const StencilView& table, std::size_t actions, double gamma,
                          std::span<double> theta, ThetaLayout layout = ThetaLayout::row_major);

// The plain twins: the test oracles.
double gauss_seidel_sweep_reference(const CsrView& table, std::size_t actions, double gamma,
                                    std::span<double> theta);
double gauss_seidel_sweep_reference(const CsrViewFloat& table, std::size_t actions, double gamma,
                                    std::span<double> theta);
double gauss_seidel_sweep_reference(const StencilView& table, std::size_t actions, double gamma,
                                    std::span<double> theta);

}  // namespace fuzzyq::kernels

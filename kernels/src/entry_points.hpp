// SPDX-License-Identifier: MIT
// No include guard: dispatch.cpp includes this once per compiled target, with
// FUZZYQ_KERNEL_TARGET naming it, and each target's kernel files include it for their own.
//
// What each target's copy of the kernels defines: the public sweeps of jacobi_sweep.hpp,
// gauss_seidel_sweep.hpp and cell_table.hpp with the same meaning, in the target's namespace.
// The public functions forward to the active target's (dispatch.cpp).

namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET {

double jacobi_sweep(const CsrView& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next, RowRange rows,
                    RowRule rule);
double jacobi_sweep(const CsrViewFloat& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next, RowRange rows,
                    RowRule rule);
double jacobi_sweep(const StencilView& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next, ThetaLayout layout,
                    RowRule rule);
double jacobi_sweep(const StencilView& table, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> theta_next, RowRange rows,
                    RowRule rule);
double jacobi_sweep_split9_window(const StencilView& table, double gamma,
                                  std::span<const double> theta, std::span<double> theta_next,
                                  std::size_t window_states, std::size_t offset, RowRange rows,
                                  RowRule rule);
double jacobi_sweep(const CellTable& table, double gamma, std::span<const double> theta,
                    std::span<double> theta_next, RowRule rule);
double jacobi_sweep_reference(const CsrView& table, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> theta_next,
                              RowRule rule);
double jacobi_sweep_reference(const CsrViewFloat& table, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> theta_next,
                              RowRule rule);
double jacobi_sweep_reference(const StencilView& table, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> theta_next,
                              RowRule rule);

double gauss_seidel_sweep(const CsrView& table, std::size_t actions, double gamma,
                          std::span<double> theta, const VisitOrder& order, RowRule rule);
double gauss_seidel_sweep(const CsrViewFloat& table, std::size_t actions, double gamma,
                          std::span<double> theta, const VisitOrder& order, RowRule rule);
double gauss_seidel_sweep(const StencilView& table, std::size_t actions, double gamma,
                          std::span<double> theta, ThetaLayout layout, const VisitOrder& order,
                          RowRule rule);
double gauss_seidel_sweep_reference(const CsrView& table, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order, RowRule rule);
double gauss_seidel_sweep_reference(const CsrViewFloat& table, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order, RowRule rule);
double gauss_seidel_sweep_reference(const StencilView& table, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order, RowRule rule);

double block_gauss_seidel_sweep(const CsrView& table, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> theta_next,
                                std::size_t blocks, RowRule rule, BlockOrder order);
double block_gauss_seidel_sweep(const CsrViewFloat& table, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> theta_next,
                                std::size_t blocks, RowRule rule, BlockOrder order);
double block_gauss_seidel_sweep(const StencilView& table, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> theta_next,
                                std::size_t blocks, ThetaLayout layout, RowRule rule,
                                BlockOrder order);
double block_gauss_seidel_sweep_reference(const CsrView& table, std::size_t actions, double gamma,
                                          std::span<const double> theta,
                                          std::span<double> theta_next, std::size_t blocks,
                                          RowRule rule, BlockOrder order);
double block_gauss_seidel_sweep_reference(const CsrViewFloat& table, std::size_t actions,
                                          double gamma, std::span<const double> theta,
                                          std::span<double> theta_next, std::size_t blocks,
                                          RowRule rule, BlockOrder order);
double block_gauss_seidel_sweep_reference(const StencilView& table, std::size_t actions,
                                          double gamma, std::span<const double> theta,
                                          std::span<double> theta_next, std::size_t blocks,
                                          RowRule rule, BlockOrder order);

// The expected rows of a stochastic table (expected_stencil_view.hpp): the paper's rule only, which
// dispatch.cpp checks once for every copy. expected_accumulate adds one node's values into the
// expectation, acc[k] = p values[k] + (first ? 0 : acc[k]) for k in [begin, end) by madd(), as the
// reference adds them, and on the last node returns the largest |acc[k] - theta[k]|.
double expected_accumulate(double p, std::span<const double> values, std::span<double> acc,
                           std::span<const double> theta, std::size_t begin, std::size_t end,
                           bool first, bool last);
double gauss_seidel_sweep(const ExpectedStencilView& table, std::size_t actions, double gamma,
                          std::span<double> theta, const VisitOrder& order);
double block_gauss_seidel_sweep(const ExpectedStencilView& table, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> theta_next,
                                std::size_t blocks, BlockOrder order);
double jacobi_sweep_reference(const ExpectedStencilView& table, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> theta_next);
double gauss_seidel_sweep_reference(const ExpectedStencilView& table, std::size_t actions,
                                    double gamma, std::span<double> theta, const VisitOrder& order);
double block_gauss_seidel_sweep_reference(const ExpectedStencilView& table, std::size_t actions,
                                          double gamma, std::span<const double> theta,
                                          std::span<double> theta_next, std::size_t blocks,
                                          BlockOrder order);

// Whether this copy's cell sweep has 8-lane registers and scatters (cell_table.hpp).
bool cell_sweep_is_wide() noexcept;

// Whether this copy has the split9 bodies (theta_layout.hpp; not a lean copy, target.hpp).
bool split9_sweeps_built() noexcept;

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET

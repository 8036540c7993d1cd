// SPDX-License-Identifier: MIT
// The public kernels: each forwards to the copy of the active CPU target (target.hpp). One switch
// per call, over a value read once: nothing next to a sweep.
#include <atomic>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzzyq/kernels/cell_table.hpp"
#include "fuzzyq/kernels/cpu_target.hpp"
#include "fuzzyq/kernels/expected_stencil_view.hpp"
#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"

#define FUZZYQ_KERNEL_TARGET baseline
#include "entry_points.hpp"
#undef FUZZYQ_KERNEL_TARGET
#if defined(FUZZYQ_KERNELS_HAVE_AVX2)
#define FUZZYQ_KERNEL_TARGET avx2
#include "entry_points.hpp"
#undef FUZZYQ_KERNEL_TARGET
#define FUZZYQ_IF_AVX2(x) x
#else
#define FUZZYQ_IF_AVX2(x)
#endif
#if defined(FUZZYQ_KERNELS_HAVE_AVX512)
#define FUZZYQ_KERNEL_TARGET avx512
#include "entry_points.hpp"
#undef FUZZYQ_KERNEL_TARGET
#define FUZZYQ_IF_AVX512(x) x
#else
#define FUZZYQ_IF_AVX512(x)
#endif

namespace fuzzyq::kernels {

namespace {

// Block Gauss-Seidel's visit order (gauss_seidel_sweep.hpp): checked here, once for every copy and
// the reference, because a state outside its block would be read and written out of bounds.
// Each block's range is tested with a count, so that a repeated state is caught as well.
void check_block_order(std::size_t states, std::size_t blocks, BlockOrder order) {
  if (order.empty() || blocks == 0 || blocks > states) return;  // the sweep reports bad blocks
  if (order.size() != states) {
    throw std::invalid_argument("block_gauss_seidel_sweep: a visit order of " +
                                std::to_string(order.size()) + " states for a table of " +
                                std::to_string(states));
  }
  std::vector<std::uint8_t> seen(states, 0);
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t lo = b * states / blocks, hi = (b + 1) * states / blocks;
    for (std::size_t k = lo; k < hi; ++k) {
      const auto i = static_cast<std::size_t>(order[k]);
      if (order[k] < 0 || i < lo || i >= hi || seen[i] != 0) {
        throw std::invalid_argument("block_gauss_seidel_sweep: position " + std::to_string(k) +
                                    " of the visit order holds state " + std::to_string(order[k]) +
                                    (order[k] >= 0 && i >= lo && i < hi
                                         ? std::string(" a second time")
                                         : ", outside block " + std::to_string(b) + "'s states [" +
                                               std::to_string(lo) + ", " + std::to_string(hi) +
                                               ")"));
      }
      seen[i] = 1;
    }
  }
}

void check_expected_rule(RowRule rule) {
  if (rule != RowRule::paper) {
    throw std::invalid_argument(
        "the self rule is not defined for a stochastic table: it solves a row's own term in "
        "closed form, which the maximum inside the expectation over the samples does not allow "
        "(use the parallel, serial or block-gs variant)");
  }
}

// A stochastic table's samples and the rule its sweeps are asked for, checked once for every copy
// and the reference: the sub-rows must be whole rows, and only the paper's rule is defined there.
void check_expected(const ExpectedStencilView& t, std::size_t actions, RowRule rule) {
  if (t.samples() == 0 || t.sub.rows() % t.samples() != 0 || actions == 0 ||
      t.rows() % actions != 0) {
    throw std::invalid_argument("expected sweep: " + std::to_string(t.sub.rows()) +
                                " sub-rows are not whole rows of " + std::to_string(t.samples()) +
                                " samples and " + std::to_string(actions) + " actions");
  }
  check_expected_rule(rule);
}

void check_blocks(std::size_t states, std::size_t blocks) {
  if (blocks == 0 || blocks > states) {
    throw std::invalid_argument("block_gauss_seidel_sweep: " + std::to_string(blocks) +
                                " blocks for " + std::to_string(states) + " states");
  }
}

bool compiled(CpuTarget target) noexcept {
  switch (target) {
    case CpuTarget::baseline:
      return true;
    case CpuTarget::avx2:
      FUZZYQ_IF_AVX2(return true;)
      break;
    case CpuTarget::avx512:
      FUZZYQ_IF_AVX512(return true;)
      break;
  }
  return false;
}

bool cpu_runs(CpuTarget target) noexcept {
#if defined(__x86_64__) && defined(__GNUC__)
  // libgcc's checks include the operating system's support of the wider registers (XGETBV).
  __builtin_cpu_init();
  switch (target) {
    case CpuTarget::baseline:
      return true;
    case CpuTarget::avx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case CpuTarget::avx512:
      return cpu_runs(CpuTarget::avx2) && __builtin_cpu_supports("avx512f") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512bw");
  }
  return false;
#else
  return target == CpuTarget::baseline;
#endif
}

bool runnable(CpuTarget target) noexcept { return compiled(target) && cpu_runs(target); }

constexpr CpuTarget kAll[] = {CpuTarget::baseline, CpuTarget::avx2, CpuTarget::avx512};

// The best runnable target at or below FUZZYQ_CPU's cap.
CpuTarget default_target() {
  CpuTarget cap = CpuTarget::avx512;
  if (const char* text = std::getenv("FUZZYQ_CPU"); text != nullptr && *text != '\0') {
    const auto parsed = parse_cpu_target(text);
    if (!parsed) {
      throw std::invalid_argument(std::string("FUZZYQ_CPU=") + text +
                                  " is not a CPU target: baseline, avx2 or avx512");
    }
    cap = *parsed;
  }
  CpuTarget best = CpuTarget::baseline;
  for (const CpuTarget t : kAll) {
    if (static_cast<int>(t) <= static_cast<int>(cap) && runnable(t)) best = t;
  }
  return best;
}

// -1 until the first kernel call resolves it.
std::atomic<int> g_active{-1};

CpuTarget active() {
  const int known = g_active.load(std::memory_order_relaxed);
  if (known >= 0) return static_cast<CpuTarget>(known);
  const CpuTarget target = default_target();
  int expected = -1;
  g_active.compare_exchange_strong(expected, static_cast<int>(target));
  return static_cast<CpuTarget>(g_active.load(std::memory_order_relaxed));
}

}  // namespace

// The active target's copy of `call`; the avx512 target's from `avx512_copy`'s namespace.
#define FUZZYQ_DISPATCH_AS(avx512_copy, call)                            \
  switch (active()) {                                                    \
    FUZZYQ_IF_AVX512(case CpuTarget::avx512 : return avx512_copy::call;) \
    FUZZYQ_IF_AVX2(case CpuTarget::avx2 : return avx2::call;)            \
    default:                                                             \
      return baseline::call;                                             \
  }
#define FUZZYQ_DISPATCH(call) FUZZYQ_DISPATCH_AS(avx512, call)
// The reference twins are compiled once per rounding (kernels/CMakeLists.txt): the avx512 copy
// shares the avx2 copy's fused twin.
#define FUZZYQ_DISPATCH_REFERENCE(call) FUZZYQ_DISPATCH_AS(avx2, call)

std::string_view cpu_target_name(CpuTarget target) noexcept {
  switch (target) {
    case CpuTarget::baseline:
      return "baseline";
    case CpuTarget::avx2:
      return "avx2";
    case CpuTarget::avx512:
      return "avx512";
  }
  return "baseline";
}

std::optional<CpuTarget> parse_cpu_target(std::string_view text) noexcept {
  for (const CpuTarget t : kAll) {
    if (text == cpu_target_name(t)) return t;
  }
  return std::nullopt;
}

std::vector<CpuTarget> compiled_cpu_targets() {
  std::vector<CpuTarget> out;
  for (const CpuTarget t : kAll) {
    if (compiled(t)) out.push_back(t);
  }
  return out;
}

std::vector<CpuTarget> runnable_cpu_targets() {
  std::vector<CpuTarget> out;
  for (const CpuTarget t : kAll) {
    if (runnable(t)) out.push_back(t);
  }
  return out;
}

CpuTarget active_cpu_target() { return active(); }

CpuTarget set_active_cpu_target(CpuTarget target) {
  if (!runnable(target)) {
    throw std::invalid_argument(
        std::string("CPU target ") + std::string(cpu_target_name(target)) + " is not " +
        (compiled(target) ? "supported by this CPU" : "compiled into this build"));
  }
  const CpuTarget before = active();
  g_active.store(static_cast<int>(target), std::memory_order_relaxed);
  return before;
}

bool cell_sweep_is_wide() noexcept {
  try {
    FUZZYQ_DISPATCH(cell_sweep_is_wide())
  } catch (const std::invalid_argument&) {
    return false;  // a bad FUZZYQ_CPU: the first sweep reports it
  }
}

bool split9_sweeps_built() noexcept {
  try {
    FUZZYQ_DISPATCH(split9_sweeps_built())
  } catch (const std::invalid_argument&) {
    return false;  // a bad FUZZYQ_CPU: the first sweep reports it
  }
}

double jacobi_sweep(const CsrView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, RowRule rule) {
  FUZZYQ_DISPATCH(jacobi_sweep(t, actions, gamma, theta, next, RowRange{0, t.rows()}, rule))
}
double jacobi_sweep(const CsrViewFloat& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, RowRule rule) {
  FUZZYQ_DISPATCH(jacobi_sweep(t, actions, gamma, theta, next, RowRange{0, t.rows()}, rule))
}
double jacobi_sweep(const CsrView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, RowRange rows,
                    RowRule rule) {
  FUZZYQ_DISPATCH(jacobi_sweep(t, actions, gamma, theta, next, rows, rule))
}
double jacobi_sweep(const CsrViewFloat& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, RowRange rows,
                    RowRule rule) {
  FUZZYQ_DISPATCH(jacobi_sweep(t, actions, gamma, theta, next, rows, rule))
}
double jacobi_sweep(const StencilView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, ThetaLayout layout,
                    RowRule rule) {
  FUZZYQ_DISPATCH(jacobi_sweep(t, actions, gamma, theta, next, layout, rule))
}
double jacobi_sweep(const StencilView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, RowRange rows,
                    RowRule rule) {
  FUZZYQ_DISPATCH(jacobi_sweep(t, actions, gamma, theta, next, rows, rule))
}
double jacobi_sweep_split9_window(const StencilView& t, double gamma, std::span<const double> theta,
                                  std::span<double> next, std::size_t window_states,
                                  std::size_t offset, RowRange rows, RowRule rule) {
  FUZZYQ_DISPATCH(
      jacobi_sweep_split9_window(t, gamma, theta, next, window_states, offset, rows, rule))
}
double jacobi_sweep(const CellTable& t, double gamma, std::span<const double> theta,
                    std::span<double> next, RowRule rule) {
  FUZZYQ_DISPATCH(jacobi_sweep(t, gamma, theta, next, rule))
}
double jacobi_sweep_reference(const CsrView& t, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> next, RowRule rule) {
  FUZZYQ_DISPATCH_REFERENCE(jacobi_sweep_reference(t, actions, gamma, theta, next, rule))
}
double jacobi_sweep_reference(const CsrViewFloat& t, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> next, RowRule rule) {
  FUZZYQ_DISPATCH_REFERENCE(jacobi_sweep_reference(t, actions, gamma, theta, next, rule))
}
double jacobi_sweep_reference(const StencilView& t, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> next, RowRule rule) {
  FUZZYQ_DISPATCH_REFERENCE(jacobi_sweep_reference(t, actions, gamma, theta, next, rule))
}

double gauss_seidel_sweep(const CsrView& t, std::size_t actions, double gamma,
                          std::span<double> theta, const VisitOrder& order, RowRule rule) {
  FUZZYQ_DISPATCH(gauss_seidel_sweep(t, actions, gamma, theta, order, rule))
}
double gauss_seidel_sweep(const CsrViewFloat& t, std::size_t actions, double gamma,
                          std::span<double> theta, const VisitOrder& order, RowRule rule) {
  FUZZYQ_DISPATCH(gauss_seidel_sweep(t, actions, gamma, theta, order, rule))
}
double gauss_seidel_sweep(const StencilView& t, std::size_t actions, double gamma,
                          std::span<double> theta, ThetaLayout layout, const VisitOrder& order,
                          RowRule rule) {
  FUZZYQ_DISPATCH(gauss_seidel_sweep(t, actions, gamma, theta, layout, order, rule))
}
double gauss_seidel_sweep_reference(const CsrView& t, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order,
                                    RowRule rule) {
  FUZZYQ_DISPATCH_REFERENCE(gauss_seidel_sweep_reference(t, actions, gamma, theta, order, rule))
}
double gauss_seidel_sweep_reference(const CsrViewFloat& t, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order,
                                    RowRule rule) {
  FUZZYQ_DISPATCH_REFERENCE(gauss_seidel_sweep_reference(t, actions, gamma, theta, order, rule))
}
double gauss_seidel_sweep_reference(const StencilView& t, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order,
                                    RowRule rule) {
  FUZZYQ_DISPATCH_REFERENCE(gauss_seidel_sweep_reference(t, actions, gamma, theta, order, rule))
}

double block_gauss_seidel_sweep(const CsrView& t, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> next,
                                std::size_t blocks, RowRule rule, BlockOrder order) {
  check_block_order(t.rows() / actions, blocks, order);
  FUZZYQ_DISPATCH(block_gauss_seidel_sweep(t, actions, gamma, theta, next, blocks, rule, order))
}
double block_gauss_seidel_sweep(const CsrViewFloat& t, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> next,
                                std::size_t blocks, RowRule rule, BlockOrder order) {
  check_block_order(t.rows() / actions, blocks, order);
  FUZZYQ_DISPATCH(block_gauss_seidel_sweep(t, actions, gamma, theta, next, blocks, rule, order))
}
double block_gauss_seidel_sweep(const StencilView& t, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> next,
                                std::size_t blocks, ThetaLayout layout, RowRule rule,
                                BlockOrder order) {
  check_block_order(t.rows() / actions, blocks, order);
  FUZZYQ_DISPATCH(
      block_gauss_seidel_sweep(t, actions, gamma, theta, next, blocks, layout, rule, order))
}
double block_gauss_seidel_sweep_reference(const CsrView& t, std::size_t actions, double gamma,
                                          std::span<const double> theta, std::span<double> next,
                                          std::size_t blocks, RowRule rule, BlockOrder order) {
  check_block_order(t.rows() / actions, blocks, order);
  FUZZYQ_DISPATCH_REFERENCE(
      block_gauss_seidel_sweep_reference(t, actions, gamma, theta, next, blocks, rule, order))
}
double block_gauss_seidel_sweep_reference(const CsrViewFloat& t, std::size_t actions, double gamma,
                                          std::span<const double> theta, std::span<double> next,
                                          std::size_t blocks, RowRule rule, BlockOrder order) {
  check_block_order(t.rows() / actions, blocks, order);
  FUZZYQ_DISPATCH_REFERENCE(
      block_gauss_seidel_sweep_reference(t, actions, gamma, theta, next, blocks, rule, order))
}
double block_gauss_seidel_sweep_reference(const StencilView& t, std::size_t actions, double gamma,
                                          std::span<const double> theta, std::span<double> next,
                                          std::size_t blocks, RowRule rule, BlockOrder order) {
  check_block_order(t.rows() / actions, blocks, order);
  FUZZYQ_DISPATCH_REFERENCE(
      block_gauss_seidel_sweep_reference(t, actions, gamma, theta, next, blocks, rule, order))
}

namespace {
// acc (+)= p values over [begin, end) in the active copy's rounding; the change on the last node.
double accumulate(double p, std::span<const double> values, std::span<double> acc,
                  std::span<const double> theta, std::size_t begin, std::size_t end, bool first,
                  bool last) {
  FUZZYQ_DISPATCH(expected_accumulate(p, values, acc, theta, begin, end, first, last))
}

// The expected Jacobi sweep over entries [begin, end) of theta_next: node s's deterministic sweep
// (sweep_node(s, into)) into theta_next for the first node and into a scratch for the others,
// each added into the expectation in node order, so that every value is
// madd(p_{K-1}, v_{K-1}, ... madd(p_0, v_0, 0)), the reference's chain.
template <class SweepNode>
double expected_jacobi(std::span<const double> probability, std::span<const double> theta,
                       std::span<double> next, std::size_t begin, std::size_t end,
                       const SweepNode& sweep_node) {
  const std::size_t k = probability.size();
  // Uninitialised: every entry of [begin, end) is written by the node's sweep before it is read.
  std::unique_ptr<double[]> scratch(k > 1 ? new double[next.size()] : nullptr);
  const std::span<double> other(scratch.get(), k > 1 ? next.size() : 0);
  double change = 0.0;
  for (std::size_t s = 0; s < k; ++s) {
    const std::span<double> into = s == 0 ? next : other;
    sweep_node(s, into);
    change = accumulate(probability[s], into, next, theta, begin, end, s == 0, s + 1 == k);
  }
  return change;
}
}  // namespace

double jacobi_sweep(const ExpectedStencilView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, RowRule rule) {
  return jacobi_sweep(t, actions, gamma, theta, next, RowRange{0, t.rows()}, rule);
}
double jacobi_sweep(const ExpectedStencilView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, RowRange rows,
                    RowRule rule) {
  check_expected(t, actions, rule);
  return expected_jacobi(
      t.probability, theta, next, rows.begin, rows.end, [&](std::size_t s, std::span<double> into) {
        (void)jacobi_sweep(t.node(s), actions, gamma, theta, into, rows, RowRule::paper);
      });
}
double jacobi_sweep(const ExpectedStencilView& t, std::size_t actions, double gamma,
                    std::span<const double> theta, std::span<double> next, ThetaLayout layout,
                    RowRule rule) {
  if (layout == ThetaLayout::row_major) return jacobi_sweep(t, actions, gamma, theta, next, rule);
  check_expected(t, actions, rule);
  // Elementwise over the whole buffers: the expectation does not care where a row sits.
  return expected_jacobi(
      t.probability, theta, next, 0, next.size(), [&](std::size_t s, std::span<double> into) {
        (void)jacobi_sweep(t.node(s), actions, gamma, theta, into, layout, RowRule::paper);
      });
}
double jacobi_sweep(const ExpectedCellTable& t, double gamma, std::span<const double> theta,
                    std::span<double> next, RowRule rule) {
  if (t.samples() == 0 || t.probability.size() != t.samples()) {
    throw std::invalid_argument("expected cell sweep: " + std::to_string(t.samples()) +
                                " node tables for " + std::to_string(t.probability.size()) +
                                " probabilities");
  }
  for (const CellTable& n : t.nodes) {
    if (n.rows != t.rows() || n.actions != t.nodes[0].actions) {
      throw std::invalid_argument("expected cell sweep: node tables of " + std::to_string(n.rows) +
                                  " and " + std::to_string(t.rows()) + " rows");
    }
  }
  check_expected_rule(rule);
  return expected_jacobi(t.probability, theta, next, 0, t.rows(),
                         [&](std::size_t s, std::span<double> into) {
                           (void)jacobi_sweep(t.nodes[s], gamma, theta, into, RowRule::paper);
                         });
}
double gauss_seidel_sweep(const ExpectedStencilView& t, std::size_t actions, double gamma,
                          std::span<double> theta, const VisitOrder& order, RowRule rule) {
  check_expected(t, actions, rule);
  FUZZYQ_DISPATCH(gauss_seidel_sweep(t, actions, gamma, theta, order))
}
double block_gauss_seidel_sweep(const ExpectedStencilView& t, std::size_t actions, double gamma,
                                std::span<const double> theta, std::span<double> next,
                                std::size_t blocks, RowRule rule, BlockOrder order) {
  check_expected(t, actions, rule);
  check_blocks(t.rows() / actions, blocks);
  check_block_order(t.rows() / actions, blocks, order);
  FUZZYQ_DISPATCH(block_gauss_seidel_sweep(t, actions, gamma, theta, next, blocks, order))
}
double jacobi_sweep_reference(const ExpectedStencilView& t, std::size_t actions, double gamma,
                              std::span<const double> theta, std::span<double> next, RowRule rule) {
  check_expected(t, actions, rule);
  FUZZYQ_DISPATCH_REFERENCE(jacobi_sweep_reference(t, actions, gamma, theta, next))
}
double gauss_seidel_sweep_reference(const ExpectedStencilView& t, std::size_t actions, double gamma,
                                    std::span<double> theta, const VisitOrder& order,
                                    RowRule rule) {
  check_expected(t, actions, rule);
  FUZZYQ_DISPATCH_REFERENCE(gauss_seidel_sweep_reference(t, actions, gamma, theta, order))
}
double block_gauss_seidel_sweep_reference(const ExpectedStencilView& t, std::size_t actions,
                                          double gamma, std::span<const double> theta,
                                          std::span<double> next, std::size_t blocks, RowRule rule,
                                          BlockOrder order) {
  check_expected(t, actions, rule);
  check_blocks(t.rows() / actions, blocks);
  check_block_order(t.rows() / actions, blocks, order);
  FUZZYQ_DISPATCH_REFERENCE(
      block_gauss_seidel_sweep_reference(t, actions, gamma, theta, next, blocks, order))
}

}  // namespace fuzzyq::kernels

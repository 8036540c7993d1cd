// SPDX-License-Identifier: MIT
// The probes of the CPU target the kernels run (fuzzyq/kernels/cpu_target.hpp): each copy of
// machine_limits.cpp is compiled for one target, like the kernels' sweeps.
#include "fuzzyq/kernels/cpu_target.hpp"
#include "machine_limits.hpp"

#define FUZZYQ_LIMITS_DECLARE(ns)                                                   \
  namespace fuzzyq::bench::ns {                                                     \
  double measure_row_floor(int threads, int corners, bool action8, FloorForm form); \
  double measure_l1_load_bandwidth(int threads);                                    \
  double measure_peak_fma(int threads);                                             \
  double measure_triad_bandwidth(int threads, std::size_t bytes);                   \
  }
FUZZYQ_LIMITS_DECLARE(baseline)
#if defined(FUZZYQ_KERNELS_HAVE_AVX2)
FUZZYQ_LIMITS_DECLARE(avx2)
#define FUZZYQ_IF_AVX2(x) x
#else
#define FUZZYQ_IF_AVX2(x)
#endif
#if defined(FUZZYQ_KERNELS_HAVE_AVX512)
FUZZYQ_LIMITS_DECLARE(avx512)
#define FUZZYQ_IF_AVX512(x) x
#else
#define FUZZYQ_IF_AVX512(x)
#endif

#define FUZZYQ_LIMITS_DISPATCH(call)                                         \
  switch (kernels::active_cpu_target()) {                                    \
    FUZZYQ_IF_AVX512(case kernels::CpuTarget::avx512 : return avx512::call;) \
    FUZZYQ_IF_AVX2(case kernels::CpuTarget::avx2 : return avx2::call;)       \
    default:                                                                 \
      return baseline::call;                                                 \
  }

namespace fuzzyq::bench {

double measure_row_floor(int threads, int corners, bool action8, FloorForm form) {
  FUZZYQ_LIMITS_DISPATCH(measure_row_floor(threads, corners, action8, form))
}
double measure_l1_load_bandwidth(int threads) {
  FUZZYQ_LIMITS_DISPATCH(measure_l1_load_bandwidth(threads))
}
double measure_peak_fma(int threads) { FUZZYQ_LIMITS_DISPATCH(measure_peak_fma(threads)) }
double measure_triad_bandwidth(int threads, std::size_t bytes) {
  FUZZYQ_LIMITS_DISPATCH(measure_triad_bandwidth(threads, bytes))
}

}  // namespace fuzzyq::bench

// SPDX-License-Identifier: MIT
#include "fuzzyq/kernels/huge_pages.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace fuzzyq::kernels {

void advise_huge_pages(void* data, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  // Only the whole huge pages inside the range: madvise needs a page-aligned start.
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data, (void)bytes;
#endif
}

void prefault_pages(void* data, std::size_t bytes) noexcept {
#if defined(__linux__)
  // MADV_POPULATE_WRITE (Linux 5.14) faults the range in, writable, as the first write would; the
  // headers of older systems lack the name, and an older kernel refuses it (EINVAL): no harm.
  constexpr int kPopulateWrite = 23;
  constexpr std::size_t kMinBytes = std::size_t{32} << 20;
  constexpr std::uintptr_t kPage = 4096, kChunk = std::uintptr_t{8} << 20;
  if (bytes < kMinBytes) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kPage - 1) & ~(kPage - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kPage - 1);
  const std::size_t chunks = (end - begin + kChunk - 1) / kChunk;
  try {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t k = range.begin(); k != range.end(); ++k) {
                          const std::uintptr_t lo = begin + k * kChunk;
                          const std::uintptr_t hi = lo + kChunk < end ? lo + kChunk : end;
                          madvise(reinterpret_cast<void*>(lo), hi - lo, kPopulateWrite);
                        }
                      });
  } catch (...) {  // a hint: the first writes fault the pages in instead
  }
#else
  (void)data, (void)bytes;
#endif
}

}  // namespace fuzzyq::kernels

// SPDX-License-Identifier: MIT
#pragma once

// Large arrays on transparent huge pages where the kernel offers them on request (Linux's
// "madvise" mode, the default on the project's machines): 2 MiB pages instead of 4 KiB ones, so
// that a sweep's scattered reads of theta miss the TLB far less and a new array faults in 512
// times fewer pages (on the project's VMs a page fault costs more than the zero-fill itself).
// Nothing changes where huge pages are unavailable.
#include <cstddef>
#include <vector>

namespace fuzzyq::kernels {

// Advises huge pages for [data, data + bytes) when it is large enough to hold some; the call is a
// hint and cannot fail.
void advise_huge_pages(void* data, std::size_t bytes) noexcept;

// Faults [data, data + bytes) in on the calling arena's threads, when it is large (32 MiB or
// more; else nothing): on the project's VMs a fresh page costs the host's allocation of it, about
// 0.7 GB/s on one core, so that the fill of a new 350 MiB table took 0.5 s; the threads do it side
// by side. A hint that cannot fail; the range's contents are unchanged.
void prefault_pages(void* data, std::size_t bytes) noexcept;

// v resized to n value-initialised elements, its storage advised onto huge pages and faulted in
// in parallel before it is first touched (for a vector that starts empty).
template <class T>
void resize_on_huge_pages(std::vector<T>& v, std::size_t n) {
  if (v.empty()) {
    v.reserve(n);
    advise_huge_pages(v.data(), v.capacity() * sizeof(T));
    prefault_pages(v.data(), n * sizeof(T));
  }
  v.resize(n);
}

}  // namespace fuzzyq::kernels

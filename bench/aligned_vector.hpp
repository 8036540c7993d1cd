// SPDX-License-Identifier: MIT
#pragma once

// std::vector<double> on 64-byte boundaries. A large std::vector comes from mmap at 16 bytes past a
// page boundary, so in the split9 layout every 64-byte line load would straddle two cache lines;
// the solver's own buffers are aligned, and the benchmarks must measure the same thing.
#include <cstddef>
#include <new>
#include <vector>

namespace fuzzyq::bench {

template <class T>
struct Aligned64 {
  using value_type = T;
  Aligned64() = default;
  template <class U>
  explicit Aligned64(const Aligned64<U>&) noexcept {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{64}));
  }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete (p, std::align_val_t{64}); }
  friend bool operator==(const Aligned64&, const Aligned64&) noexcept { return true; }
};

using AlignedVector = std::vector<double, Aligned64<double>>;

}  // namespace fuzzyq::bench

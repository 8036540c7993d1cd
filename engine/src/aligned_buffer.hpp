// SPDX-License-Identifier: MIT
#pragma once

// A zero-filled array of doubles on a 64-byte boundary, so that in the split9 layout every state's
// actions 0-7 are exactly one cache line (std::vector only promises 16 bytes), on huge pages where
// the system offers them (kernels/huge_pages.hpp).
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <span>
#include <utility>

#include "fuzzyq/kernels/huge_pages.hpp"

namespace fuzzyq::detail {

class AlignedBuffer {
 public:
  explicit AlignedBuffer(std::size_t n) : size_(n) {
    if (n == 0) return;
    const std::size_t bytes = (n * sizeof(double) + 63) / 64 * 64;
    data_.reset(static_cast<double*>(std::aligned_alloc(64, bytes)));
    if (!data_) throw std::bad_alloc();
    kernels::advise_huge_pages(data_.get(), bytes);
    kernels::prefault_pages(data_.get(), bytes);
    for (std::size_t i = 0; i < n; ++i) data_[i] = 0.0;
  }
  std::span<double> span() noexcept { return {data_.get(), size_}; }
  void swap(AlignedBuffer& other) noexcept {
    std::swap(data_, other.data_);
    std::swap(size_, other.size_);
  }

 private:
  struct Free {
    void operator()(double* p) const noexcept { std::free(p); }
  };
  std::unique_ptr<double[], Free> data_;
  std::size_t size_;
};

}  // namespace fuzzyq::detail

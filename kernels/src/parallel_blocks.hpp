// SPDX-License-Identifier: MIT
#pragma once

// The kernels' only contact with oneTBB. A sweep's threads are a parallel reduction (or loop) over
// blocks of thousands of rows; the work of a block is the copy's own code, the scheduling around
// it is not. So the scheduling is compiled once, in parallel_blocks.cpp, and reaches a block
// through one indirect call: the per-target copies include no oneTBB header and instantiate no
// oneTBB template per row body, which was about a third of their compile time (docs/DESIGN.md,
// build flavours), for a call per block of 4096 rows.
//
// The declarations in fuzzyq::kernels::detail are defined once (baseline code); the templates in
// the target's namespace wrap a lambda of the copy, which is compiled with the copy's instructions.

#include <cstddef>

namespace fuzzyq::kernels::detail {

// block(context, begin, end) for blocks of [begin, end) of at least `grain` indices (the last may
// be shorter), on the threads of the calling arena; the largest value returned, or 0 for an empty
// range. What a block throws reaches the caller, as from oneTBB.
using BlockMax = double (*)(const void* context, std::size_t begin, std::size_t end);
double parallel_block_max(std::size_t begin, std::size_t end, std::size_t grain, BlockMax block,
                          const void* context);

// each(context, i) for every i in [0, n), one task per index.
using EachIndex = void (*)(const void* context, std::size_t i);
void parallel_each_index(std::size_t n, EachIndex each, const void* context);

// Whether the task group running the caller was cancelled (the engine's SweepCanceller).
bool task_group_cancelling() noexcept;

}  // namespace fuzzyq::kernels::detail

#if defined(FUZZYQ_KERNEL_TARGET)
namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail {

// The largest block(b, e) over blocks of [begin, end): kernels::detail::parallel_block_max with
// `block` (a callable of the copy) behind a function pointer.
template <class Block>
double parallel_block_max(std::size_t begin, std::size_t end, std::size_t grain,
                          const Block& block) {
  return kernels::detail::parallel_block_max(
      begin, end, grain,
      [](const void* context, std::size_t b, std::size_t e) {
        return (*static_cast<const Block*>(context))(b, e);
      },
      &block);
}

// each(i) for every i in [0, n), one task per index.
template <class Each>
void parallel_each_index(std::size_t n, const Each& each) {
  kernels::detail::parallel_each_index(
      n, [](const void* context, std::size_t i) { (*static_cast<const Each*>(context))(i); },
      &each);
}

inline bool task_group_cancelling() noexcept { return kernels::detail::task_group_cancelling(); }

}  // namespace fuzzyq::kernels::FUZZYQ_KERNEL_TARGET::detail
#endif

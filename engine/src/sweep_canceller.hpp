// SPDX-License-Identifier: MIT
#pragma once

// Stops honoured within a sweep: a thread of its own asks the caller's StopRequest every 10 ms
// while a sweep runs and, once it holds, cancels the sweep's oneTBB task group, so that its
// parallel_for starts no more row blocks and returns within a block's time, however long the
// whole sweep would take. Only a double-buffered sweep (Jacobi, block Gauss-Seidel) may be
// cancelled: its theta is still the one the last whole sweep left.
#include <oneapi/tbb/task_group.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "fuzzyq/solver.hpp"

namespace fuzzyq::detail {

class SweepCanceller {
 public:
  explicit SweepCanceller(const StopRequest& stop) : stop_(stop) {
    if (stop_) watcher_ = std::thread([this] { watch(); });
  }
  SweepCanceller(const SweepCanceller&) = delete;
  SweepCanceller& operator=(const SweepCanceller&) = delete;
  ~SweepCanceller() {
    {
      const std::lock_guard lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    if (watcher_.joinable()) watcher_.join();
  }

  // Runs sweep() (which runs its own parallel_for) as a task of a group this cancels on a stop;
  // false when it was cancelled, and what it wrote is then to be thrown away.
  template <class Sweep>
  [[nodiscard]] bool run(const Sweep& sweep) {
    if (!stop_) {
      sweep();
      return true;
    }
    tbb::task_group_context context;
    {
      const std::lock_guard lock(mutex_);
      current_ = &context;
    }
    tbb::task_group group(context);
    // run_and_wait resets the context it waited on: its status says whether it was cancelled.
    const tbb::task_group_status status = group.run_and_wait([&] { sweep(); });
    {
      const std::lock_guard lock(mutex_);
      current_ = nullptr;
    }
    return status != tbb::task_group_status::canceled;
  }

 private:
  void watch() {
    std::unique_lock lock(mutex_);
    while (!done_) {
      wake_.wait_for(lock, std::chrono::milliseconds(10));
      if (current_ != nullptr && stop_()) current_->cancel_group_execution();
    }
  }

  const StopRequest& stop_;
  std::mutex mutex_;
  std::condition_variable wake_;
  tbb::task_group_context* current_ = nullptr;
  bool done_ = false;
  std::thread watcher_;
};

}  // namespace fuzzyq::detail

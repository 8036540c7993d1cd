// SPDX-License-Identifier: MIT
#pragma once

// Long work seen from Python: it runs on a thread of its own without the GIL while Python's thread
// runs the signal handlers every 50 ms, so that Ctrl-C (KeyboardInterrupt) or a callback's
// exception stops it and is raised once it has stopped.
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <future>
#include <mutex>
#include <optional>
#include <utility>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq::python {

namespace py = pybind11;
using namespace pybind11::literals;

// A solve in progress, seen from Python: the first Python error (a callback's, or Ctrl-C's
// KeyboardInterrupt) and the stop it asks for.
class Interruption {
 public:
  void record(std::exception_ptr e) {
    const std::lock_guard lock(mutex_);
    if (!error_) error_ = std::move(e);
    stop_ = true;
  }
  [[nodiscard]] bool stop() const noexcept { return stop_; }
  void rethrow() {
    if (error_) std::rethrow_exception(error_);
  }

  // The observer the solve runs: calls progress (with the GIL) with the sweep's report; a
  // callback that returns False stops the solve, one that raises stops it and raises.
  IterationObserver observer(const std::optional<py::function>& progress) {
    return [this, progress](const IterationReport& r) {
      if (progress) {
        py::gil_scoped_acquire gil;
        try {
          const py::object answer = (*progress)(
              py::dict("variant"_a = std::string(to_string(r.variant)), "iteration"_a = r.iteration,
                       "delta"_a = r.delta, "target_delta"_a = r.target_delta,
                       "seconds"_a = r.seconds, "max_iterations"_a = r.max_iterations));
          if (!answer.is_none() && !answer.cast<bool>()) return ObserverAction::stop;
        } catch (...) {
          record(std::current_exception());
        }
      }
      return stop_ ? ObserverAction::stop : ObserverAction::proceed;
    };
  }

 private:
  std::mutex mutex_;
  std::exception_ptr error_;
  std::atomic<bool> stop_{false};
};

// Runs work() on a thread of its own while this, Python's thread, waits without the GIL and every
// 50 ms takes it to run Python's signal handlers (which run on the main thread only): Ctrl-C's
// KeyboardInterrupt asks the solve to stop after its sweep and is raised once it has.
template <class Work>
auto run_interruptibly(Interruption& interruption, Work work) {
  auto done = std::async(std::launch::async, std::move(work));
  bool signalled = false;
  while (true) {
    {
      py::gil_scoped_release unlocked;
      if (done.wait_for(std::chrono::milliseconds(50)) == std::future_status::ready) break;
    }
    if (!signalled && PyErr_CheckSignals() != 0) {
      signalled = true;
      interruption.record(std::make_exception_ptr(py::error_already_set()));
    }
  }
  auto out = done.get();  // the library's own error, if any, first
  interruption.rethrow();
  return out;
}

// work(stop) on a thread of its own as above, where stop() says whether Ctrl-C came; work that
// ends by throwing fuzzyq::Cancelled once it did is the KeyboardInterrupt, raised here.
template <class Work>
auto interruptibly(Work work) {
  Interruption interruption;
  const auto stop = [&interruption] { return interruption.stop(); };
  using Out = decltype(work(stop));
  return run_interruptibly(interruption, [&]() -> Out {
    try {
      return work(stop);
    } catch (const Cancelled&) {
      if (!interruption.stop()) throw;
      return Out{};
    }
  });
}

}  // namespace fuzzyq::python

// SPDX-License-Identifier: MIT
#pragma once

// A model of "expensive calls" for the tests: another model behind Model::step_batch with a large
// batch_size(), as a model written in Python is, counting its calls and their sizes.
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/model.hpp"

namespace fuzzyq::testing {

class BatchedModel final : public Model {
 public:
  BatchedModel(std::shared_ptr<const Model> inner, std::size_t batch)
      : inner_(std::move(inner)), batch_(batch) {}

  [[nodiscard]] std::string name() const override { return inner_->name(); }
  [[nodiscard]] std::size_t state_dim() const override { return inner_->state_dim(); }
  [[nodiscard]] std::size_t action_dim() const override { return inner_->action_dim(); }
  [[nodiscard]] Box state_bounds() const override { return inner_->state_bounds(); }
  [[nodiscard]] double sample_time() const override { return inner_->sample_time(); }
  [[nodiscard]] double max_abs_reward() const override { return inner_->max_abs_reward(); }
  [[nodiscard]] bool has_goal() const override { return inner_->has_goal(); }
  [[nodiscard]] bool in_goal(std::span<const double> x) const override {
    return inner_->in_goal(x);
  }
  [[nodiscard]] std::size_t batch_size() const override { return batch_; }
  StepOutcome step(std::span<const double> x, std::span<const double> u,
                   std::span<double> next) const override {
    return inner_->step(x, u, next);
  }
  void step_batch(std::span<const double> x, std::span<const double> u, std::span<double> next,
                  std::span<double> reward, std::span<std::uint8_t> terminal) const override {
    {
      const std::lock_guard lock(mutex_);
      sizes_.push_back(reward.size());
    }
    if (fail_) throw InputError("refused by the test");
    inner_->step_batch(x, u, next, reward, terminal);
  }

  [[nodiscard]] std::vector<Noise> noise() const override { return inner_->noise(); }
  StepOutcome step_disturbed(std::span<const double> x, std::span<const double> u,
                             std::span<const double> w, std::span<double> next) const override {
    return inner_->step_disturbed(x, u, w, next);
  }
  void step_batch_disturbed(std::span<const double> x, std::span<const double> u,
                            std::span<const double> w, std::span<double> next,
                            std::span<double> reward,
                            std::span<std::uint8_t> terminal) const override {
    {
      const std::lock_guard lock(mutex_);
      sizes_.push_back(reward.size());
    }
    if (fail_) throw InputError("refused by the test");
    inner_->step_batch_disturbed(x, u, w, next, reward, terminal);
  }

  // The sizes of the step_batch calls so far, in no particular order.
  [[nodiscard]] std::vector<std::size_t> sizes() const {
    const std::lock_guard lock(mutex_);
    return sizes_;
  }
  void fail(bool on) { fail_ = on; }

 private:
  std::shared_ptr<const Model> inner_;
  std::size_t batch_;
  bool fail_ = false;
  mutable std::mutex mutex_;
  mutable std::vector<std::size_t> sizes_;
};

}  // namespace fuzzyq::testing

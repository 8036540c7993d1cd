// SPDX-License-Identifier: MIT
#include "fuzzyq/model.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace fuzzyq {

namespace {
std::vector<std::string> numbered(const char* prefix, std::size_t n) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < n; ++k) names.push_back(fmt::format("{}{}", prefix, k));
  return names;
}
}  // namespace

void Model::step_batch(std::span<const double> x, std::span<const double> u, std::span<double> next,
                       std::span<double> reward, std::span<std::uint8_t> terminal) const {
  const std::size_t dx = state_dim(), du = action_dim();
  for (std::size_t i = 0; i < reward.size(); ++i) {
    const StepOutcome out =
        step(x.subspan(i * dx, dx), u.subspan(i * du, du), next.subspan(i * dx, dx));
    reward[i] = out.reward;
    terminal[i] = out.terminal ? 1 : 0;
  }
}

StepOutcome Model::step_disturbed(std::span<const double> x, std::span<const double> u,
                                  std::span<const double> w, std::span<double> next) const {
  if (!w.empty()) {
    throw std::logic_error(fmt::format(
        "model '{}' declares {} disturbances but does not override step_disturbed(x, u, w, next), "
        "which says how they act",
        name(), w.size()));
  }
  return step(x, u, next);
}

void Model::step_batch_disturbed(std::span<const double> x, std::span<const double> u,
                                 std::span<const double> w, std::span<double> next,
                                 std::span<double> reward, std::span<std::uint8_t> terminal) const {
  const std::size_t n = reward.size();
  if (n == 0) return;
  const std::size_t dw = w.size() / n;
  if (dw == 0) {
    step_batch(x, u, next, reward, terminal);
    return;
  }
  const std::size_t dx = state_dim(), du = action_dim();
  for (std::size_t i = 0; i < n; ++i) {
    const StepOutcome out = step_disturbed(x.subspan(i * dx, dx), u.subspan(i * du, du),
                                           w.subspan(i * dw, dw), next.subspan(i * dx, dx));
    reward[i] = out.reward;
    terminal[i] = out.terminal ? 1 : 0;
  }
}

std::vector<std::string> Model::state_names() const { return numbered("x", state_dim()); }
std::vector<std::string> Model::action_names() const { return numbered("u", action_dim()); }
std::vector<std::string> Model::state_units() const {
  return std::vector<std::string>(state_dim());
}
std::vector<std::string> Model::action_units() const {
  return std::vector<std::string>(action_dim());
}

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#include "fuzzyq/log.hpp"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <mutex>

namespace fuzzyq {

namespace {

std::shared_ptr<spdlog::logger> make_default() {
  // Not registered with spdlog, so that it can clash with no name an application uses.
  auto l = std::make_shared<spdlog::logger>("libfuzzyq",
                                            std::make_shared<spdlog::sinks::stderr_sink_mt>());
  l->set_level(spdlog::level::warn);
  return l;
}

std::mutex& guard() {
  static std::mutex m;
  return m;
}

std::shared_ptr<spdlog::logger>& current() {
  static std::shared_ptr<spdlog::logger> l = make_default();
  return l;
}

}  // namespace

std::shared_ptr<spdlog::logger> logger() {
  const std::lock_guard lock(guard());
  return current();
}

void set_logger(std::shared_ptr<spdlog::logger> l) {
  const std::lock_guard lock(guard());
  current() = l ? std::move(l) : make_default();
}

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#include "fuzzyq/sweep_plan.hpp"

#include <stdexcept>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/kernels/cpu_target.hpp"

namespace fuzzyq {

std::string kernels_cpu_target() {
  try {
    return std::string(kernels::cpu_target_name(kernels::active_cpu_target()));
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());  // the environment is input too
  }
}

}  // namespace fuzzyq

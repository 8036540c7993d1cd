// SPDX-License-Identifier: MIT
#pragma once

namespace fuzzyq {
// The library version, from the project() call in CMakeLists.txt.
[[nodiscard]] const char* version() noexcept;
}  // namespace fuzzyq

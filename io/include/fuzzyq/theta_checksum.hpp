// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace fuzzyq {

// The checksum `theta_fnv1a` that solutions and checkpoints record of a theta file's data
// (docs/FORMATS.md): FNV-1a, 64 bits, over the doubles' bytes in row order. It continues block by
// block, so that writers that hold theta in parts (a distributed solve's ranks, each its own rows)
// reach the value of the whole: theta_checksum(b, theta_checksum(a)) is that of a, then b. It
// detects damage and edits, not a forger who recomputes it.
inline constexpr std::uint64_t kThetaChecksumStart = 14695981039346656037ULL;
[[nodiscard]] std::uint64_t theta_checksum(std::span<const double> block,
                                           std::uint64_t so_far = kThetaChecksumStart) noexcept;
// As the files record it: 16 hex digits.
[[nodiscard]] std::string theta_checksum_hex(std::uint64_t checksum);

}  // namespace fuzzyq

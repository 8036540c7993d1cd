// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace fuzzyq {

// A 2-D float64 array as NumPy's .npy format 1.0 stores it: little-endian, C order.
struct NpyMatrix {
  std::size_t rows = 0;
  std::size_t cols = 0;
  std::vector<double> data;   // rows x cols, row-major
  std::size_t first_row = 0;  // of the file's rows, when only some were read (read_npy_rows)
};

// Writes atomically (temporary file, then rename). Throws std::runtime_error on I/O failure.
void write_npy(const std::filesystem::path& path, std::span<const double> data, std::size_t rows,
               std::size_t cols);

// The bytes write_npy puts before the data of a rows x cols array (a multiple of 64): for writers
// that place the data themselves (a distributed solve's ranks, each its own rows).
[[nodiscard]] std::string npy_matrix_prefix(std::size_t rows, std::size_t cols);

// A 1-D array of float64, float32, int32, int64, uint64 or uint8 (for exporting compiled tables).
template <class T>
void write_npy_vector(const std::filesystem::path& path, std::span<const T> data);

// Reads a file written by write_npy or by numpy.save of a 2-D float64 C-order array. Throws
// std::runtime_error naming the file and what is wrong with it.
[[nodiscard]] NpyMatrix read_npy(const std::filesystem::path& path);

// Rows [first, first + count) of a file read_npy reads, which must have shape (rows, cols)
// (fuzzyq::InputError otherwise): read_npy's checks, then only those rows are read. For a reader
// that holds part of a theta (a distributed solve's rank, its own rows).
[[nodiscard]] NpyMatrix read_npy_rows(const std::filesystem::path& path, std::size_t rows,
                                      std::size_t cols, std::size_t first, std::size_t count);

// fuzzyq::InputError naming `path` and the first entry (row, column) that is NaN or infinite: for
// theta files, which must be finite wherever they are read.
void require_finite(const NpyMatrix& m, const std::filesystem::path& path);

// Reads a 1-D array written by write_npy_vector<T> (or numpy.save) whose dtype is T's.
template <class T>
[[nodiscard]] std::vector<T> read_npy_vector(const std::filesystem::path& path);

}  // namespace fuzzyq

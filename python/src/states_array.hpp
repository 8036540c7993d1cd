// SPDX-License-Identifier: MIT
#pragma once

// States given from Python: an array-like of rows, one state each, checked once.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <utility>

namespace fuzzyq::python {

using StatesArray =
    pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>;

// X as rows of states: (n, dims), or one state (dims,). Returns the rows and whether X was one;
// `name` is what the messages call it.
inline std::pair<StatesArray, bool> states_of(const pybind11::object& x, std::size_t dims,
                                              const char* name = "X") {
  auto a = StatesArray::ensure(x);
  if (!a) throw std::invalid_argument(fmt::format("{} must be an array of numbers", name));
  const bool one = a.ndim() == 1;
  if (one) a = a.reshape({pybind11::ssize_t{1}, a.shape(0)});
  if (a.ndim() != 2 || static_cast<std::size_t>(a.shape(1)) != dims) {
    throw std::invalid_argument(fmt::format(
        "{} must have shape (n, {}) or ({},): {} components per row", name, dims, dims, dims));
  }
  const double* p = a.data();
  for (pybind11::ssize_t k = 0; k < a.size(); ++k) {
    if (!std::isfinite(p[k])) {
      throw std::invalid_argument(
          fmt::format("{} row {} column {} is {}", name, k / a.shape(1), k % a.shape(1), p[k]));
    }
  }
  return {a, one};
}

}  // namespace fuzzyq::python

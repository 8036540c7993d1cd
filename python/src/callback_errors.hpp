// SPDX-License-Identifier: MIT
#pragma once

// An exception raised by the user's own function (a model's step or goal) crosses the library as
// a fuzzyq::InputError naming the samples; the Python exception itself is kept here, so that the
// InputError Python sees has it as its __cause__ (with its traceback), and a KeyboardInterrupt
// or SystemExit raised inside the function is raised again as itself.
#include <pybind11/pybind11.h>

namespace fuzzyq::python {

// Keeps `e` (the first one since the last take), with the GIL held.
void keep_callback_error(pybind11::error_already_set& e);

// The exception kept (None when none), and forgets it; with the GIL held.
[[nodiscard]] pybind11::object take_callback_error();

// Registers the translation of fuzzyq::InputError that attaches the kept exception: after the
// library's own exceptions are registered (translators registered later are tried first).
void register_callback_errors(pybind11::module_& m, const pybind11::object& input_error);

}  // namespace fuzzyq::python

// SPDX-License-Identifier: MIT
// fuzzyq._fuzzyq: the library's errors as Python exceptions, then each part's bindings.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "callback_errors.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/version.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_fuzzyq, m) {
  m.doc() = "libfuzzyq: fuzzy Q-iteration for continuous-state control (the C++ extension)";
  m.attr("__version__") = fuzzyq::version();
  // InputError is a std::invalid_argument, and a bad value in Python is a ValueError: so is it.
  const auto& input_error =
      py::register_exception<fuzzyq::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<fuzzyq::NumericalFailure>(m, "NumericalFailure", PyExc_ArithmeticError);
  py::register_exception<fuzzyq::IoError>(m, "IoError", PyExc_OSError);
  py::register_exception<fuzzyq::ResourceError>(m, "ResourceError", PyExc_MemoryError);
  // Tried before the plain translation above: an InputError from the user's own function carries
  // that function's exception as its __cause__.
  // Their docstrings: what each means and which Python exception it also is.
  const auto doc = [&m](const char* name, const char* text) {
    py::setattr(m.attr(name), "__doc__", py::str(text));
  };
  doc("InputError",
      "Invalid input, named with its value and where it came from (a problem file's line and key, "
      "an option, a model's sample); also a ValueError. A user function's own exception is its "
      "__cause__.");
  doc("NumericalFailure",
      "A computation that cannot be carried out as asked (an integration that cannot reach the "
      "sample time, a solve whose delta is not finite); also an ArithmeticError.");
  doc("IoError", "A file that cannot be read or written, named; also an OSError.");
  doc("ResourceError",
      "Work refused before it starts because it would need more memory than allowed or "
      "available (the need and its parts named); also a MemoryError.");
  fuzzyq::python::register_callback_errors(m, input_error);
  fuzzyq::python::bind_problems(m);
  fuzzyq::python::bind_models(m);
  fuzzyq::python::bind_results(m);
  fuzzyq::python::bind_solve(m);
  fuzzyq::python::bind_files(m);
  fuzzyq::python::bind_figures(m);
  fuzzyq::python::bind_integrators(m);
  fuzzyq::python::bind_tables(m);
}

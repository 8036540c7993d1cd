// SPDX-License-Identifier: MIT
#include "callback_errors.hpp"

#include <exception>

#include "fuzzyq/errors.hpp"

namespace py = pybind11;

namespace fuzzyq::python {

namespace {

// The kept exception. A raw reference under the GIL, never destroyed at exit (a py::object
// destroyed after the interpreter is gone would crash).
PyObject*& kept() {
  static PyObject* value = nullptr;
  return value;
}

}  // namespace

void keep_callback_error(py::error_already_set& e) {
  if (kept() != nullptr) return;
  py::object value = e.value();
  if (!value) return;
  // The traceback on the exception object itself, so that chaining shows the user's frames.
  if (e.trace()) PyException_SetTraceback(value.ptr(), e.trace().ptr());
  kept() = value.release().ptr();
}

py::object take_callback_error() {
  PyObject* value = kept();
  kept() = nullptr;
  return value != nullptr ? py::reinterpret_steal<py::object>(value) : py::none();
}

void register_callback_errors(py::module_& /*m*/, const py::object& input_error) {
  // The module keeps the exception type alive; a raw pointer here is enough for the translator.
  static PyObject* type = input_error.ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      const py::object cause = take_callback_error();
      // Ctrl-C and sys.exit() inside the user's function are not input errors: raised as
      // themselves, unchanged.
      if (!cause.is_none() && (PyErr_GivenExceptionMatches(cause.ptr(), PyExc_KeyboardInterrupt) ||
                               PyErr_GivenExceptionMatches(cause.ptr(), PyExc_SystemExit))) {
        PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(cause.ptr())), cause.ptr());
        return;
      }
      py::object error = py::reinterpret_borrow<py::object>(type)(e.what());
      if (!cause.is_none()) PyException_SetCause(error.ptr(), cause.inc_ref().ptr());
      PyErr_SetObject(type, error.ptr());
    }
  });
}

}  // namespace fuzzyq::python

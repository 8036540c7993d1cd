// SPDX-License-Identifier: MIT
#pragma once

// The library's error classes, so that a caller (and the command line's exit status) can tell a
// bad input from a failing disk or a solve gone non-finite. Each is-a standard exception, so code
// that catches std::invalid_argument or std::runtime_error keeps working. Messages name the value
// and where it came from (the file and key, or the option).
#include <stdexcept>
#include <string>

namespace fuzzyq {

// A file's contents or a value that is not valid input: a malformed .npy, a table whose weights do
// not sum to 1, a results.json of another problem, a theta with a NaN.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Reading or writing failed: a missing or unreadable file, an unwritable directory, a full disk.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The iteration produced a value that is not finite (a table or start that lets theta grow
// without bound): the solve stops instead of reporting garbage as converged.
class NumericalFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A job that would not fit: its memory estimate exceeds what the machine has (or what the caller
// allows); refused before anything large is allocated, with both numbers.
class ResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Work its caller asked to stop (CompileOptions::stop_requested): nothing was computed that the
// caller may use.
class Cancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Inside a catch block: the exception being handled, again, its message prefixed with `context`
// (an option and its value, a file; nothing when empty) and of the same kind among the above and
// std::invalid_argument, so that a caller still tells a bad input from a failing disk. Any other
// exception passes on as it is.
[[noreturn]] inline void rethrow_in(const std::string& context) {
  const auto text = [&](const std::exception& e) {
    return context.empty() ? std::string(e.what()) : context + ": " + e.what();
  };
  try {
    throw;
  } catch (const InputError& e) {
    throw InputError(text(e));
  } catch (const IoError& e) {
    throw IoError(text(e));
  } catch (const NumericalFailure& e) {
    throw NumericalFailure(text(e));
  } catch (const ResourceError& e) {
    throw ResourceError(text(e));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(text(e));
  }
}

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
// on_every_rank: one rank's failure becomes every rank's, so that all of them stop together with
// one message (the lowest failing rank's) and the exit status of its kind, instead of the others
// waiting forever in their next collective.
#include <fmt/format.h>
#include <mpi.h>

#include <climits>
#include <stdexcept>
#include <string>

#include "fuzzyq/distributed.hpp"
#include "fuzzyq/errors.hpp"

namespace fuzzyq::distributed {

namespace {

enum Kind : int { kRuntime, kInput, kNumerical, kIo, kResource, kInvalidArgument };

Kind kind_of(const std::exception& e) {
  if (dynamic_cast<const InputError*>(&e) != nullptr) return kInput;
  if (dynamic_cast<const NumericalFailure*>(&e) != nullptr) return kNumerical;
  if (dynamic_cast<const IoError*>(&e) != nullptr) return kIo;
  if (dynamic_cast<const ResourceError*>(&e) != nullptr) return kResource;
  if (dynamic_cast<const std::invalid_argument*>(&e) != nullptr) return kInvalidArgument;
  return kRuntime;
}

[[noreturn]] void raise(int kind, const std::string& message) {
  switch (kind) {
    case kInput:
      throw InputError(message);
    case kNumerical:
      throw NumericalFailure(message);
    case kIo:
      throw IoError(message);
    case kResource:
      throw ResourceError(message);
    case kInvalidArgument:
      throw std::invalid_argument(message);
    default:
      throw std::runtime_error(message);
  }
}

}  // namespace

void on_every_rank(MPI_Comm comm, const std::function<void()>& work) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  std::string message;
  int kind = kRuntime;
  bool failed = false;
  try {
    work();
  } catch (const std::exception& e) {
    failed = true;
    message = e.what();
    kind = kind_of(e);
  } catch (...) {
    failed = true;
    message = "an exception that is not a std::exception";
  }
  int mine = failed ? rank : INT_MAX, first = INT_MAX;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == INT_MAX) return;
  // The failing rank tells everyone what happened.
  int head[2] = {kind, static_cast<int>(message.size())};
  MPI_Bcast(head, 2, MPI_INT, first, comm);
  message.resize(static_cast<std::size_t>(head[1]));
  MPI_Bcast(message.data(), head[1], MPI_CHAR, first, comm);
  raise(head[0], fmt::format("rank {} of {}: {}", first, ranks, message));
}

}  // namespace fuzzyq::distributed

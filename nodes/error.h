// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <stdexcept>
#include <string>

namespace crease {

/// What went wrong, as the caller must react to it. The CLI maps these to its exit codes
/// (docs/conventions.md, "Exit codes and errors"): BadInput 2, Processing 1, Transient 75.
enum class ErrorKind {
  BadInput,    ///< the user's files or options are wrong; retrying the same job cannot help
  Processing,  ///< the inputs were acceptable but the computation failed
  Transient,   ///< a passing condition (resource busy, interrupted); the same job may succeed later
};

/// The one error type every Crease module throws. The message names the file (when there is one)
/// and the problem, in words a user can act on.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

/// Memory ran out: Transient (the same job may fit on a machine with more, or later), and a type
/// of its own so that a host that manages memory itself can say so (OpenFX's kOfxStatErrMemory).
class OutOfMemory : public Error {
 public:
  explicit OutOfMemory(const std::string& message) : Error(ErrorKind::Transient, message) {}
};

[[noreturn]] inline void throw_bad_input(const std::string& message) {
  throw Error(ErrorKind::BadInput, message);
}
[[noreturn]] inline void throw_processing(const std::string& message) {
  throw Error(ErrorKind::Processing, message);
}

}  // namespace crease

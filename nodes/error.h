// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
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

/// The longest message an Error keeps, in bytes. A longer one (a 200 MB path or JSON value
/// echoed whole) keeps its first and last kMaxMessageBytes / 2 bytes, where the file and the
/// problem are, around "[… N bytes …]", cut at UTF-8 character boundaries.
inline constexpr std::size_t kMaxMessageBytes = 4000;

inline std::string shortened_message(const std::string& message) {
  if (message.size() <= kMaxMessageBytes) return message;
  const auto continuation = [&](std::size_t i) {
    return (static_cast<unsigned char>(message[i]) & 0xC0) == 0x80;
  };
  std::size_t head = kMaxMessageBytes / 2, tail = message.size() - kMaxMessageBytes / 2;
  while (head > 0 && continuation(head)) --head;
  while (tail < message.size() && continuation(tail)) ++tail;
  return message.substr(0, head) + "[… " + std::to_string(tail - head) + " bytes …]" +
         message.substr(tail);
}

/// The one error type every Crease module throws. The message names the file (when there is one)
/// and the problem, in words a user can act on; see kMaxMessageBytes for its length.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message)
      : std::runtime_error(shortened_message(message)), kind_(kind) {}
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

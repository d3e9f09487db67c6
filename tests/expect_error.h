// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "nodes/error.h"

namespace crease::test {

/// The Error that `fn` throws, or nothing when it returns (other exceptions pass through).
template <class Fn>
std::optional<Error> error_of(Fn&& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e;
  }
  return std::nullopt;
}

/// The kind of the Error that `fn` throws (and its message, into `message` when given); a test
/// failure when it throws none.
template <class Fn>
ErrorKind error_kind_of(Fn&& fn, std::string* message = nullptr) {
  try {
    fn();
  } catch (const Error& e) {
    if (message) *message = e.what();
    return e.kind();
  }
  ADD_FAILURE() << "no crease::Error was thrown";
  return ErrorKind::Transient;
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// Runs `f`, which must throw a BadInput Error whose message holds every one of `needles`.
template <class F>
void expect_bad_input(F&& f, std::initializer_list<std::string> needles) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one mentioning '" << *needles.begin() << "'";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput) << e.what();
    for (const std::string& needle : needles)
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
          << "'" << needle << "' not in: " << e.what();
  }
}

template <class F>
void expect_bad_input(F&& f, const std::string& needle) {
  expect_bad_input(std::forward<F>(f), {needle});
}

}  // namespace crease::test

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <pybind11/pybind11.h>

namespace crease::python {

/// Adds the exception types to the module and translates Crease's errors (nodes/error.h) into
/// them, with the messages the CLI prints:
///
///   crease.Error           RuntimeError   the inputs were acceptable, the computation failed
///                                         (the CLI's exit 1; also any other C++ exception)
///   crease.BadInput        Error and      the arguments, arrays or files are wrong; retrying
///                          ValueError     cannot help (exit 2)
///   crease.TransientError  Error          a passing condition: the same call may succeed
///                                         later (exit 75)
///
/// std::bad_alloc stays Python's MemoryError; Python's own exceptions (KeyboardInterrupt, an
/// error in a callback) pass through unchanged.
void add_errors(pybind11::module_& m);

}  // namespace crease::python

// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <utility>

#include <Python.h>
#include <pybind11/pybind11.h>

namespace crease::python {

/// What a long call made with the GIL released runs between two of its passes (a render's
/// sample passes): it takes the GIL, lets Python run its signal handlers, so that Ctrl-C raises
/// KeyboardInterrupt there, and calls the caller's progress(done, total). A Python exception
/// from either is thrown as pybind11::error_already_set, which unwinds the call (its outputs
/// are never committed) and reaches the caller as itself.
class PassCallback {
 public:
  explicit PassCallback(pybind11::object progress) : progress_(std::move(progress)) {}
  PassCallback(const PassCallback&) = delete;
  PassCallback& operator=(const PassCallback&) = delete;
  ~PassCallback() {
    pybind11::gil_scoped_acquire gil;  // progress_ is released with the GIL held
    progress_ = pybind11::object();
  }

  void operator()(int done, int total) const {
    pybind11::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
    if (!progress_.is_none()) progress_(done, total);
  }

 private:
  pybind11::object progress_;
};

}  // namespace crease::python

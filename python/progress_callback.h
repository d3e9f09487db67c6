// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <utility>

#include <Python.h>
#include <pybind11/pybind11.h>

namespace crease::python {

/// What a long call made with the GIL released runs at each of its reports (a render's sample
/// passes, a refinement's iterations): it takes the GIL, lets Python run its signal handlers, so
/// that Ctrl-C raises KeyboardInterrupt there, and calls the caller's progress with the report.
/// A Python exception from either is thrown as pybind11::error_already_set, which unwinds the
/// call (its outputs are never committed) and reaches the caller as itself.
class ProgressCallback {
 public:
  explicit ProgressCallback(pybind11::object progress) : progress_(std::move(progress)) {}
  ProgressCallback(const ProgressCallback&) = delete;
  ProgressCallback& operator=(const ProgressCallback&) = delete;
  ~ProgressCallback() {
    pybind11::gil_scoped_acquire gil;  // progress_ is released with the GIL held
    progress_ = pybind11::object();
  }

  /// progress(done, total) after pass `done` of `total`.
  void passes(int done, int total) const { report(done, total); }
  /// progress(what) with a stage's or an iteration's description.
  void message(const std::string& what) const { report(what); }

 private:
  template <class... Args>
  void report(const Args&... args) const {
    pybind11::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
    if (!progress_.is_none()) progress_(args...);
  }

  pybind11::object progress_;
};

}  // namespace crease::python

// SPDX-License-Identifier: Apache-2.0
#include "python/errors.h"

#include <exception>
#include <new>

#include <Python.h>

#include "nodes/error.h"

namespace crease::python {
namespace py = pybind11;

namespace {

// New references, owned by the module for the interpreter's lifetime.
PyObject* error_type = nullptr;
PyObject* bad_input_type = nullptr;
PyObject* transient_type = nullptr;

PyObject* new_type(const char* name, const char* doc, PyObject* bases) {
  PyObject* type = PyErr_NewExceptionWithDoc(name, doc, bases, nullptr);
  if (type == nullptr) throw py::error_already_set();
  return type;
}

}  // namespace

void add_errors(py::module_& m) {
  error_type = new_type("crease.Error",
                        "A Crease call failed although its inputs were acceptable (the CLI's exit "
                        "status 1); the base of Crease's exceptions.",
                        PyExc_RuntimeError);
  py::tuple bad_bases = py::make_tuple(py::handle(error_type), py::handle(PyExc_ValueError));
  bad_input_type = new_type("crease.BadInput",
                            "The arguments, arrays or files are wrong; retrying the same call "
                            "cannot help (the CLI's exit status 2). Also a ValueError.",
                            bad_bases.ptr());
  transient_type = new_type("crease.TransientError",
                            "A passing condition (memory, a busy resource): the same call may "
                            "succeed later (the CLI's exit status 75).",
                            error_type);
  m.add_object("Error", py::handle(error_type));
  m.add_object("BadInput", py::handle(bad_input_type));
  m.add_object("TransientError", py::handle(transient_type));

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception&) {
      throw;  // pybind11's own, mapped to Python's types by its translator
    } catch (const py::error_already_set&) {
      throw;  // a Python exception raised in a callback or by a signal handler
    } catch (const std::bad_alloc&) {
      throw;  // MemoryError
    } catch (const Error& e) {
      PyObject* type = e.kind() == ErrorKind::BadInput    ? bad_input_type
                       : e.kind() == ErrorKind::Transient ? transient_type
                                                          : error_type;
      PyErr_SetString(type, e.what());
    } catch (const std::exception& e) {
      PyErr_SetString(error_type, e.what());
    }
  });
}

}  // namespace crease::python

// SPDX-License-Identifier: Apache-2.0
// crease._crease, the extension module behind the crease package (python/crease/__init__.py).
#include <pybind11/pybind11.h>

#include "python/bindings.h"
#include "python/errors.h"

PYBIND11_MODULE(_crease, m) {
  m.doc() = "Crease: fine facial detail from photos, and relighting (the C++ library's bindings)";
  m.attr("__version__") = CREASE_VERSION;
  crease::python::add_errors(m);
  crease::python::bind_images(m);
  crease::python::bind_detail(m);
  crease::python::bind_normals(m);
  crease::python::bind_expression(m);
  crease::python::bind_render(m);
  crease::python::bind_run(m);
  crease::python::bind_capture(m);
  crease::python::bind_mesh(m);
}

// SPDX-License-Identifier: Apache-2.0
#pragma once

// The parts of the crease module, each added by its own file: thin front ends over the same
// method/, io/, nodes/ and renderer/ calls as the CLI's commands, so a binding's numbers are its
// command's.

#include <pybind11/pybind11.h>

namespace crease::python {

void bind_images(pybind11::module_& m);      // read_image, write_image, ImageFile
void bind_detail(pybind11::module_& m);      // diff, apply, blend
void bind_normals(pybind11::module_& m);     // sfs, photometric_stereo
void bind_expression(pybind11::module_& m);  // ExpressionSpace: solve, solve_sequence
void bind_render(pybind11::module_& m);      // render
void bind_run(pybind11::module_& m);         // run
void bind_capture(pybind11::module_& m);     // detect_markers, triangulate
void bind_mesh(pybind11::module_& m);        // fit, bake

}  // namespace crease::python

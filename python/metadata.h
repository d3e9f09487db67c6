// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <OpenImageIO/paramlist.h>
#include <pybind11/pybind11.h>

namespace crease::python {

/// An image's metadata as a dict: each attribute's name to an int, a float or a str, or a list
/// of them for attributes of several values (a matrix's 16 floats, row by row; a rational's
/// numerator and denominator).
pybind11::dict metadata_dict(const OIIO::ParamValueList& metadata);

/// Sets `metadata`'s attributes from a dict of the forms above: an int (32-bit), a float, a str,
/// or a list of one kind — floats of 2, 3, 9 or 16 values become a vector or matrix (EXR's v2f,
/// v3f, m33f, m44f), other lengths a float array. Throws BadInput naming `role` and the key for
/// any other value.
void set_metadata(OIIO::ParamValueList& metadata, const pybind11::dict& values,
                  const std::string& role);

}  // namespace crease::python

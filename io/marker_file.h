// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>

#include "io/atomic_output.h"
#include "nodes/capture/markers.h"

namespace crease {

/// Reads a markers CSV (docs/formats/markers.md): a header line `name,x,y` (2D: pixels of one
/// image, x right, y down as stored) or `name,x,y,z` (3D: world units), then one row per marker.
/// Header names are matched without regard to case or surrounding spaces; fields may be
/// double-quoted (RFC 4180, `""` for a quote inside); blank lines are skipped; a UTF-8 byte-order
/// mark is ignored. Rows keep the file's order, but markers are matched by name, never by order.
///
/// Throws BadInput naming the file and line (`neutral.csv:4: ...`) for: a missing or unreadable
/// file, a first line that is not one of the two headers, a row with the wrong number of fields,
/// an empty name, a coordinate that is not a finite number (NaN, inf, text), a name that appears
/// twice (naming the line of the first), an unterminated quote, a file with no markers, and one
/// with more than kMaxMarkers.
Markers read_marker_file(const std::filesystem::path& path);

/// The most markers a file may hold: a face carries tens to a few hundred, and `markers detect`
/// with a 10⁶-marker layout had not finished after 30 s.
inline constexpr int kMaxMarkers = 10000;

/// Writes `markers` as a markers CSV (2 or 3 columns, as markers.dimensions()) through `out`
/// and commits it. Coordinates are written in the shortest form that reads back to the same
/// double, so a file written and read again holds the same values. Names holding a comma,
/// quote or surrounding spaces are quoted. Throws Processing for markers that could not be
/// read back: a dimension other than 2 or 3, empty, repeated or multi-line names, non-finite
/// values.
void write_marker_file(AtomicOutput& out, const Markers& markers);

}  // namespace crease

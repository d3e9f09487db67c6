// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "io/colour_program.h"
#include "lookdev/display_lut.h"
#include "lookdev/report.h"
#include "nodes/image/image_view.h"

namespace crease::lookdev {

/// The report's data files. A page opened from file:// may not fetch() or read pixels of files
/// it loads, so everything reaches it as scripts that call a function of report.js:
///   report/data.js       creaseReport.data(JSON)          what report_json() gives
///   report/cells/I.js    creaseReport.pixels(I, "PACKED") cell I's beauty RGB (encode_rgb())
///   report/luts/I.js     creaseReport.program(I, JSON)    view I's steps (program_json()), or
///                        creaseReport.lut(I, "PACKED")    view I's lattice (encode_lut())
///
/// PACKED is base64 of zlib-deflated bytes (RFC 1950, what DecompressionStream('deflate')
/// inflates) of P planes of N values of W bytes each (W = 2: binary16, W = 4: binary32): each
/// plane is the values' bit patterns as unsigned W-byte numbers, each replaced by its difference
/// (mod 2^(8W)) from the one before it in the plane (the first from 0); then all planes' lowest
/// bytes, then all their next bytes, up to the highest. NaN is 0; for W = 2 values are rounded
/// to the nearest binary16 and beyond ±65504 are ±65504.
std::string pack_planes(const std::vector<float>& planar, int planes, int width);

/// `image`'s first three channels as three binary32 planes (R, G, B), each row by row from the
/// top: the page sees the render's own float values, as `crease convert` does.
std::string encode_rgb(const ConstImageView& image);
/// A lattice's values as three binary16 planes (its outputs' R, G, B), in DisplayLut::values'
/// order.
std::string encode_lut(const DisplayLut& lut);
/// A colour program (io/colour_program.h) for the page: one object per step, {"op": KIND} with
/// KIND ColourStep's kind and the kind's parameters: matrix `m` (12 numbers, row-major 3 × 4);
/// clamp `scale`, `offset`, `lo`, `hi` (null for none); log and exp `base`; power `gamma` and
/// `negative`; the monitor curves `gamma`, `offset` and `negative`; table `x0`, `x1` and
/// `values` (R's, then G's, then B's).
nlohmann::ordered_json program_json(const std::vector<ColourStep>& steps);

/// `value` as JSON text safe inside a script and an HTML page: ASCII only, with <, > and &
/// written as \u003c, \u003e, \u0026, so that no name (a variant called `</script>`) can end the
/// script or start markup.
std::string script_json(const nlohmann::ordered_json& value);

/// One `report/` data file's text: `creaseReport.NAME(ARGUMENTS);` with a newline.
std::string script_call(const std::string& name, const std::string& arguments);

/// A number for the page: +inf (a PSNR of identical images) as the string "inf".
nlohmann::ordered_json report_number(double v);

}  // namespace crease::lookdev

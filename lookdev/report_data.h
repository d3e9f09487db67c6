// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "lookdev/display_lut.h"
#include "lookdev/report.h"
#include "nodes/image/image_view.h"

namespace crease::lookdev {

/// The report's data files. A page opened from file:// may not fetch() or read pixels of files
/// it loads, so everything reaches it as scripts that call a function of report.js:
///   report/data.js       creaseReport.data(JSON)          what report_json() gives
///   report/cells/I.js    creaseReport.pixels(I, "PACKED") cell I's beauty RGB (encode_rgb())
///   report/luts/I.js     creaseReport.lut(I, "PACKED")    view I's lattice (encode_lut())
///
/// PACKED is base64 of zlib-deflated bytes (RFC 1950, what DecompressionStream('deflate')
/// inflates) of P planes of N float16 values each: each plane is the values' binary16 bit
/// patterns as unsigned 16-bit numbers, each replaced by its difference (mod 2^16) from the one
/// before it in the plane (the first from 0); then all planes' low bytes, then all their high
/// bytes. Values are rounded to the nearest binary16; beyond ±65504 they are ±65504, NaN is 0.
std::string pack_half_planes(const std::vector<float>& planar, int planes);

/// `image`'s first three channels as three planes (R, G, B), each row by row from the top.
std::string encode_rgb(const ConstImageView& image);
/// A lattice's values as three planes (its outputs' R, G, B), in DisplayLut::values' order.
std::string encode_lut(const DisplayLut& lut);

/// `value` as JSON text safe inside a script and an HTML page: ASCII only, with <, > and &
/// written as \u003c, \u003e, \u0026, so that no name (a variant called `</script>`) can end the
/// script or start markup.
std::string script_json(const nlohmann::ordered_json& value);

/// One `report/` data file's text: `creaseReport.NAME(ARGUMENTS);` with a newline.
std::string script_call(const std::string& name, const std::string& arguments);

/// A number for the page: +inf (a PSNR of identical images) as the string "inf".
nlohmann::ordered_json report_number(double v);

}  // namespace crease::lookdev

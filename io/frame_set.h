// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace crease {

/// The frames of a frame set (docs/conventions.md, "Frame tokens and frame sets"), in
/// ascending order, each once:
/// `1001-1100` (a range, both ends included), `1-100x2` (every 2nd frame from the start:
/// 1, 3, ..., 99), `1,5,10-20` (a comma-separated list of frames and ranges), `42` (one frame).
/// Frames may be negative (`-10--1`, `-5-5`); spaces around items are allowed. Throws BadInput
/// quoting `text` for an empty set or item, a malformed number, a range whose end is before its
/// start, a step that is not a positive integer, a number outside int, and a set of more than
/// ten million frames (a typo such as 1-10000000000 rather than a real job).
std::vector<int> parse_frame_set(std::string_view text);

/// True when `path` holds a frame token (see expand_frame_path).
bool has_frame_token(std::string_view path);

/// The widest padding a frame token may ask for, in digits (an int frame has at most 10).
inline constexpr std::size_t kMaxFramePadding = 16;

/// `path` with every frame token replaced by `frame`. Tokens:
/// - `#`, `##`, `####`...: one digit per `#`, zero-padded (Nuke's convention: `#` alone is
///   unpadded, `####` gives 0042).
/// - `@`, `@@`...: the same, one digit per `@` (Maya FCheck's convention, where `@@@` pads to
///   three digits and a lone `@` is unpadded). Some tools (Shake, RV) read a lone `#` as four
///   digits; Crease does not: one symbol is always one digit, so `#` and `@` agree.
/// - `%d`, `%04d` (printf: zero-padded to the width, Nuke and most renderers).
/// - `$F`, `$F4` (Houdini: unpadded, or zero-padded to the digit's width); `$F` followed by a
///   letter (`$FPS`, `$FSTART`) is another Houdini variable and is left alone.
/// Padding counts digits; a negative frame gets a `-` before its padded digits (`####`, -7:
/// -0007). Characters that form no token are copied. A token padding to more than
/// kMaxFramePadding digits is a BadInput Error (here and in has_frame_token).
std::string expand_frame_path(std::string_view path, int frame);

}  // namespace crease

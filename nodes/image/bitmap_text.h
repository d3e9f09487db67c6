// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "nodes/image/image_view.h"

namespace crease {

/// Text drawn into images with Crease's own bitmap font: one glyph per character, each a grid of
/// kGlyphWidth × kGlyphHeight font pixels that are either ink or empty (hard edges, no
/// antialiasing), enlarged by an integer scale so that one font pixel is scale × scale image
/// pixels.
///
/// The grid's rows 0–6 hold capitals, digits and the lowercase letters' bodies (capitals fill
/// rows 0–6; lowercase bodies rows 2–6); rows 7–8 hold the descenders of g, j, p, q, y and the
/// marks that hang below the line (, ; _ |). Characters sit side by side kGlyphAdvance font
/// pixels apart, one empty font pixel between neighbours.
///
/// Characters: text is UTF-8, one glyph per code point. Printable ASCII (U+0020–U+007E) has its
/// glyphs; U+2026 (…) is three dots on the line, the mark `fit_text` uses; every other code point
/// (control characters, '\n' and '\t' included: text is a single line) and every byte that does
/// not start or continue a well-formed UTF-8 sequence is drawn as a hollow box, one glyph wide.
inline constexpr int kGlyphWidth = 5;    ///< font pixels across a glyph
inline constexpr int kGlyphHeight = 9;   ///< font pixels down a glyph, descenders included
inline constexpr int kGlyphAdvance = 6;  ///< font pixels from one character's left to the next's

/// The glyph drawn for code point `c`: rows top to bottom, each row's five font pixels in bits
/// 4 (leftmost, value 16) to 0 (rightmost, value 1); a set bit is ink.
std::array<std::uint8_t, kGlyphHeight> glyph_rows(char32_t c);

/// How `draw_text` colours its pixels.
struct TextStyle {
  int scale = 1;  ///< image pixels per font pixel, each way; 1 to 64
  std::array<float, 3> colour{1.0f, 1.0f, 1.0f};
  /// Draws, before the ink, the 3 × 3 font pixels around every ink font pixel in
  /// `outline_colour`: a border one font pixel (scale image pixels) thick round every stroke,
  /// which keeps text readable on any image. It reaches one font pixel beyond the box
  /// `text_width` × `text_height` on every side.
  bool outline = false;
  std::array<float, 3> outline_colour{0.0f, 0.0f, 0.0f};
};

/// The width in image pixels of `text` drawn at `scale` (1 to 64), from its first glyph's left
/// edge to its last glyph's right edge: scale × (kGlyphAdvance × n − 1) for n ≥ 1 code points
/// (as `draw_text` counts them), 0 for empty text. The outline is not included.
/// Throws Error (Processing) for a scale outside 1–64 or a width beyond the range of int.
int text_width(std::string_view text, int scale);

/// The height in image pixels of a line of text at `scale` (1 to 64): scale × kGlyphHeight, the
/// same for every text (descender rows included). The outline is not included.
int text_height(int scale);

/// `text` itself when text_width(text, scale) ≤ max_width; otherwise the longest run of its first
/// code points followed by "…" (U+2026) whose width is ≤ max_width; empty when not even "…" fits.
/// Bytes that are not well-formed UTF-8 are kept as they are (each counts as one glyph).
std::string fit_text(std::string_view text, int max_width, int scale);

/// Draws `text` with the top-left corner of its first glyph's grid at image pixel (x, y): code
/// point i's grid starts at x + i × kGlyphAdvance × scale. Ink font pixels set channels 0–2 to
/// `style.colour` (the outline's to `style.outline_colour`); every other pixel, and every other
/// channel, is left as it was.
///
/// Only pixels inside both `region` and `dst.bounds()` are written: text running off the image
/// or the region is cut there, and (x, y) may lie anywhere, outside the image too. The pixels
/// written depend only on the arguments, so any split of a region into parts gives the same image
/// as the whole, at any thread count (the drawing itself runs on the calling thread).
/// Throws Error (Processing) when `dst` has fewer than three channels or the scale is outside 1–64.
void draw_text(const ImageView& dst, const Rect& region, int x, int y, std::string_view text,
               const TextStyle& style);

}  // namespace crease

// Frame text. FreeType (this file's .cc is its only includer) renders DejaVu Sans
// (/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf, Debian fonts-dejavu-core; DMIASIM_FONT names
// another file) as antialiased coverage, composited onto the frame after readback. When FreeType
// is not built in or the font file cannot be loaded, a small bitmap font of our own is used
// instead, and stderr says so once per process: ASCII 32..126, each glyph 5 pixels wide and 8 rows
// tall (a 5x7 body with one descender row), advanced 6 pixels per character, 9 rows per line,
// scaled by whole pixels.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "image/raster.h"
#include "render/scene/types.h"

namespace dmiasim::font {

inline constexpr int kGlyphW = 5;
inline constexpr int kGlyphH = 8;
inline constexpr int kAdvance = 6;     ///< font pixels per character
inline constexpr int kLineHeight = 9;  ///< font pixels per line

/// Row `row` (0 = top) of the glyph for `ch` as 5 bits, bit 4 = leftmost pixel.
/// Characters outside 32..126 draw as '?'.
std::uint8_t glyph_row(char ch, int row);

/// Whether pixel (col, row) of the glyph for `ch` is set.
inline bool glyph_pixel(char ch, int col, int row) {
  return (glyph_row(ch, row) >> (kGlyphW - 1 - col)) & 1u;
}

/// Width of a single-line text in font pixels (no trailing spacing).
inline int text_width(std::string_view s) {
  return s.empty() ? 0 : static_cast<int>(s.size()) * kAdvance - 1;
}

// ---- the text of frames (FreeType, or the bitmap font as the fallback) ----------------------

/// "DejaVu Sans (FreeType)" or "bitmap font (...why...)"; loads the font on first use.
std::string face_description();
/// True when FreeType and the font file are in use.
bool using_freetype();

/// Pixels a line of text of nominal size `size_px` takes: ceil(1.25 * size_px).
int line_px(int size_px);
/// Width of `s` in pixels at `size_px` (sum of the glyph advances).
int measure_px(std::string_view s, int size_px);
/// Blends `s` onto `img` (3 or 4 channels, either row order) with its line's top-left corner at
/// (x_px, top_px) (rounded to whole pixels), clipped to the image. Same input, same pixels.
void draw_text(image::Raster& img, float x_px, float top_px, std::string_view s, int size_px, Rgba colour);

}  // namespace dmiasim::font

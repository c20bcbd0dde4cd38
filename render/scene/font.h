// A small bitmap font of our own: ASCII 32..126, each glyph 5 pixels wide and 8 rows tall (a 5x7
// body with one descender row), advanced 6 pixels per character, 9 rows per line.
#pragma once

#include <cstdint>
#include <string_view>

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

}  // namespace dmiasim::font

// Where things go in a frame: the lattice fills the top of the image with its aspect ratio kept,
// and a strip of text_strip_px(width) pixels below it holds the status line and the scale bar.
#pragma once

#include "core/cell.h"
#include "render/frame_renderer.h"
#include "render/scene/types.h"

namespace dmiasim {

/// Nominal text size of a frame this wide: width / 62 px (13 px at 800, 26 px at 1600), at least
/// 7 px; the text follows the frame size.
int text_size_px(int width_px);
/// Lines of text in the strip: the status line, the F line, and the legend's two lines.
inline constexpr int kStripLines = 4;
/// Height of the text strip under the lattice: kStripLines lines of font::line_px(text size) and
/// a margin of a third of the text size above and below.
int text_strip_px(int width_px);
/// The margin around the strip's text.
int text_margin_px(int width_px);

struct FrameLayout {
  int width_px = 0;
  int height_px = 0;      ///< the whole frame: map_height_px + strip_px
  int map_height_px = 0;  ///< the lattice area, rows [0, map_height_px)
  int strip_px = 0;       ///< the text strip, rows [map_height_px, height_px)
  int lattice_w = 0;      ///< cells
  int lattice_h = 0;      ///< cells
  double cell_m = 1.0;
  double cell_w_px = 1.0;  ///< one cell's width in pixels
  double cell_h_px = 1.0;  ///< one cell's height in pixels (differs from cell_w_px by rounding only)

  /// World metres (y up) -> image pixels (y down).
  Px to_px(const Vec2& p_m) const;
};

/// The layout of a frame of `size` showing a lattice_w x lattice_h lattice of cell_m cells.
FrameLayout make_layout(FrameSize size, int lattice_w, int lattice_h, double cell_m);

/// A "nice" scale-bar length (1, 2 or 5 times a power of ten metres) near target_m.
double nice_length_m(double target_m);

}  // namespace dmiasim

#include "render/scene/layout.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "render/scene/font.h"

namespace dmiasim {

int text_size_px(int width_px) { return std::max(7, (width_px + 31) / 62); }

int text_margin_px(int width_px) { return std::max(2, text_size_px(width_px) / 3); }

int text_strip_px(int width_px) {
  return kStripLines * font::line_px(text_size_px(width_px)) + 2 * text_margin_px(width_px);
}

namespace {
constexpr int kMinSidePx = 16;
}  // namespace

FrameSize frame_size(const Model& model, const OutputSpec& out) {
  const int w_cells = std::max(1, model.width > 0 ? model.width : model.spec.width);
  const int h_cells = std::max(1, model.height > 0 ? model.height : model.spec.height);
  const long wanted = out.pixels_per_cell > 0 ? static_cast<long>(out.pixels_per_cell) * w_cells
                                              : static_cast<long>(out.frame_width_px);
  // Both sides within kMaxFrameSidePx, the lattice's aspect ratio kept: a tall lattice (10 x 1000
  // cells at 800 px wide would be 80,000 rows) gets a narrower frame, never a refused one.
  int width = static_cast<int>(std::clamp<long>(wanted, kMinSidePx, kMaxFrameSidePx));
  const auto map_rows = [&](int w) {
    return static_cast<long>(std::max(1.0, std::round(static_cast<double>(w) * h_cells / w_cells)));
  };
  while (width > kMinSidePx && map_rows(width) + text_strip_px(width) > kMaxFrameSidePx) {
    const double fit = static_cast<double>(kMaxFrameSidePx - text_strip_px(width)) * w_cells / h_cells;
    width = std::max(kMinSidePx, std::min(width - 1, static_cast<int>(std::floor(fit))));
  }
  FrameSize size;
  size.width_px = width;
  size.height_px = static_cast<int>(std::min<long>(map_rows(width), kMaxFrameSidePx - text_strip_px(width))) +
                   text_strip_px(width);
  return size;
}

FrameLayout make_layout(FrameSize size, int lattice_w, int lattice_h, double cell_m) {
  assert(size.width_px > 0 && size.height_px > 0 && lattice_w > 0 && lattice_h > 0 && cell_m > 0);
  FrameLayout l;
  l.width_px = size.width_px;
  l.height_px = size.height_px;
  l.strip_px = std::min(text_strip_px(size.width_px), size.height_px - 1);
  l.map_height_px = size.height_px - l.strip_px;
  l.lattice_w = lattice_w;
  l.lattice_h = lattice_h;
  l.cell_m = cell_m;
  l.cell_w_px = static_cast<double>(l.width_px) / lattice_w;
  l.cell_h_px = static_cast<double>(l.map_height_px) / lattice_h;
  return l;
}

Px FrameLayout::to_px(const Vec2& p_m) const {
  return {static_cast<float>(p_m.x() / cell_m * cell_w_px),
          static_cast<float>(map_height_px - p_m.y() / cell_m * cell_h_px)};
}

double nice_length_m(double target_m) {
  if (!(target_m > 0.0) || !std::isfinite(target_m)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(target_m)));
  const double r = target_m / decade;  // in [1, 10)
  const double mult = r < 1.5 ? 1.0 : (r < 3.5 ? 2.0 : (r < 7.5 ? 5.0 : 10.0));
  return mult * decade;
}

}  // namespace dmiasim

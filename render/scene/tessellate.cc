#include "render/scene/tessellate.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "render/scene/font.h"

namespace dmiasim {

int circle_segments(float radius_px) {
  const double n = std::ceil(2.0 * std::numbers::pi * std::max(0.0f, radius_px) / 2.0);
  return static_cast<int>(std::clamp(n, 12.0, 128.0));
}

namespace {

void tri(std::vector<Vertex>& out, Px a, Px b, Px c, Rgba col) {
  out.push_back({a.x, a.y, col});
  out.push_back({b.x, b.y, col});
  out.push_back({c.x, c.y, col});
}

void quad(std::vector<Vertex>& out, float x0, float y0, float x1, float y1, Rgba col) {
  tri(out, {x0, y0}, {x1, y0}, {x1, y1}, col);
  tri(out, {x0, y0}, {x1, y1}, {x0, y1}, col);
}

void fan(std::vector<Vertex>& out, Px c, float r, Rgba col) {
  if (!(r > 0.0f)) return;
  const int n = circle_segments(r);
  Px prev{c.x + r, c.y};
  for (int i = 1; i <= n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    const Px p{c.x + r * static_cast<float>(std::cos(a)), c.y + r * static_cast<float>(std::sin(a))};
    tri(out, c, prev, p, col);
    prev = p;
  }
}

void segment(std::vector<Vertex>& out, Px a, Px b, float half_w, Rgba col) {
  const float dx = b.x - a.x, dy = b.y - a.y;
  const float len = std::hypot(dx, dy);
  if (!(len > 0.0f)) return;
  const float nx = -dy / len * half_w, ny = dx / len * half_w;  // unit normal times half width
  const Px a0{a.x + nx, a.y + ny}, a1{a.x - nx, a.y - ny};
  const Px b0{b.x + nx, b.y + ny}, b1{b.x - nx, b.y - ny};
  tri(out, a0, b0, b1, col);
  tri(out, a0, b1, a1, col);
}

void polyline(std::vector<Vertex>& out, const Shape& s) {
  const std::size_t n = s.points.size();
  if (n < 2) return;
  const float half_w = 0.5f * s.width_px;
  const std::size_t segs = s.closed ? n : n - 1;
  for (std::size_t i = 0; i < segs; ++i) segment(out, s.points[i], s.points[(i + 1) % n], half_w, s.colour);
  // Round joins hide the notches between quads; below 3 px the notch is under a pixel.
  if (s.width_px >= 3.0f) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!s.closed && (i == 0 || i + 1 == n)) continue;
      fan(out, s.points[i], half_w, s.colour);
    }
  }
}

void text(std::vector<Vertex>& out, const Shape& s) {
  const float p = s.text_px;
  const float x0 = s.points[0].x, y0 = s.points[0].y;
  for (std::size_t k = 0; k < s.text.size(); ++k) {
    const float gx = x0 + static_cast<float>(k * font::kAdvance) * p;
    for (int row = 0; row < font::kGlyphH; ++row) {
      const std::uint8_t bits = font::glyph_row(s.text[k], row);
      int col = 0;
      while (col < font::kGlyphW) {
        if (!((bits >> (font::kGlyphW - 1 - col)) & 1u)) {
          ++col;
          continue;
        }
        const int c0 = col;
        while (col < font::kGlyphW && ((bits >> (font::kGlyphW - 1 - col)) & 1u)) ++col;
        quad(out, gx + static_cast<float>(c0) * p, y0 + static_cast<float>(row) * p,
             gx + static_cast<float>(col) * p, y0 + static_cast<float>(row + 1) * p, s.colour);
      }
    }
  }
}

}  // namespace

void tessellate(const Shape& s, std::vector<Vertex>& out) {
  switch (s.kind) {
    case DrawKind::Polygon:
      for (std::size_t i = 1; i + 1 < s.points.size(); ++i) tri(out, s.points[0], s.points[i], s.points[i + 1], s.colour);
      break;
    case DrawKind::Polyline: polyline(out, s); break;
    case DrawKind::Circle:
      if (!s.points.empty()) fan(out, s.points[0], s.radius_px, s.colour);
      break;
    case DrawKind::Text:
      if (!s.points.empty()) text(out, s);
      break;
  }
}

void tessellate(const Scene& scene, std::vector<Vertex>& out) {
  for (const Shape& s : scene.shapes) tessellate(s, out);
}

}  // namespace dmiasim

#include "render/scene/tessellate.h"

#include <algorithm>
#include <cmath>
#include <numbers>


namespace dmiasim {

int circle_segments(float radius_px) {
  const double n = std::ceil(2.0 * std::numbers::pi * std::max(0.0f, radius_px) / 2.0);
  return static_cast<int>(std::clamp(n, 12.0, 128.0));
}

namespace {

constexpr float kFringePx = 0.5f;  // the fringe spans +-0.5 px around the true edge

Rgba clear(Rgba c) {
  c.a = 0;
  return c;
}

void tri(std::vector<Vertex>& out, Px a, Rgba ca, Px b, Rgba cb, Px c, Rgba cc) {
  out.push_back({a.x, a.y, ca});
  out.push_back({b.x, b.y, cb});
  out.push_back({c.x, c.y, cc});
}

void tri(std::vector<Vertex>& out, Px a, Px b, Px c, Rgba col) { tri(out, a, col, b, col, c, col); }

/// Quad a0-a1-b1-b0 where the a side has colour ca and the b side cb.
void band(std::vector<Vertex>& out, Px a0, Px a1, Rgba ca, Px b0, Px b1, Rgba cb) {
  tri(out, a0, ca, a1, ca, b1, cb);
  tri(out, a0, ca, b1, cb, b0, cb);
}

void quad(std::vector<Vertex>& out, float x0, float y0, float x1, float y1, Rgba col) {
  tri(out, {x0, y0}, {x1, y0}, {x1, y1}, col);
  tri(out, {x0, y0}, {x1, y1}, {x0, y1}, col);
}

Px on_circle(Px c, float r, int i, int n) {
  const double a = 2.0 * std::numbers::pi * i / n;
  return {c.x + r * static_cast<float>(std::cos(a)), c.y + r * static_cast<float>(std::sin(a))};
}

void disc(std::vector<Vertex>& out, Px c, float r, Rgba col, bool feather) {
  if (!(r > 0.0f)) return;
  const int n = circle_segments(r);
  if (!feather) {
    for (int i = 0; i < n; ++i) tri(out, c, on_circle(c, r, i, n), on_circle(c, r, i + 1, n), col);
    return;
  }
  // Below a pixel the disc fades instead of shrinking to nothing.
  Rgba core = col;
  if (r < kFringePx * 2) core.a = static_cast<std::uint8_t>(col.a * r / (kFringePx * 2));
  const float r_in = std::max(0.0f, r - kFringePx), r_out = std::max(r, kFringePx) + kFringePx;
  for (int i = 0; i < n; ++i) {
    const Px i0 = on_circle(c, r_in, i, n), i1 = on_circle(c, r_in, i + 1, n);
    if (r_in > 0.0f) tri(out, c, i0, i1, core);
    band(out, i0, i1, core, on_circle(c, r_out, i, n), on_circle(c, r_out, i + 1, n), clear(col));
  }
}

Px add(Px a, Px d, float s) { return {a.x + d.x * s, a.y + d.y * s}; }

/// A polyline piece with mitred joins: off[i] is the unit offset direction at point i, scaled so
/// that offsetting by h keeps the strip h wide on both adjacent segments.
void strip(std::vector<Vertex>& out, const std::vector<Px>& p, const std::vector<Px>& off, bool closed,
           float half_w, Rgba col, bool feather) {
  const std::size_t n = p.size();
  const std::size_t segs = closed ? n : n - 1;
  if (!feather) {
    for (std::size_t i = 0; i < segs; ++i) {
      const std::size_t j = (i + 1) % n;
      band(out, add(p[i], off[i], half_w), add(p[j], off[j], half_w), col, add(p[i], off[i], -half_w),
           add(p[j], off[j], -half_w), col);
    }
    return;
  }
  Rgba core = col;
  if (half_w < kFringePx) core.a = static_cast<std::uint8_t>(col.a * half_w / kFringePx);  // thinner than 1 px
  const float h_in = std::max(0.0f, half_w - kFringePx), h_out = std::max(half_w, kFringePx) + kFringePx;
  for (std::size_t i = 0; i < segs; ++i) {
    const std::size_t j = (i + 1) % n;
    const Px li = add(p[i], off[i], h_in), lj = add(p[j], off[j], h_in);
    const Px ri = add(p[i], off[i], -h_in), rj = add(p[j], off[j], -h_in);
    if (h_in > 0.0f) band(out, li, lj, core, ri, rj, core);
    band(out, li, lj, core, add(p[i], off[i], h_out), add(p[j], off[j], h_out), clear(col));
    band(out, ri, rj, core, add(p[i], off[i], -h_out), add(p[j], off[j], -h_out), clear(col));
  }
}

void polyline(std::vector<Vertex>& out, const Shape& s, bool feather) {
  // Repeated points would give zero-length segments without a direction.
  std::vector<Px> p;
  p.reserve(s.points.size());
  for (Px q : s.points) {
    if (p.empty() || std::hypot(q.x - p.back().x, q.y - p.back().y) > 1e-4f) p.push_back(q);
  }
  bool closed = s.closed;
  if (closed && p.size() > 2 && std::hypot(p.front().x - p.back().x, p.front().y - p.back().y) <= 1e-4f) p.pop_back();
  // A point where the line goes straight on adds triangles but no shape (a path through cell
  // centres is mostly straight runs): llvmpipe pays per triangle and per 4x4 block each touches.
  {
    std::size_t kept = 1;
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
      const Px a = p[kept - 1], b = p[i], c = p[i + 1];
      const float ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y;
      const float cross = ux * vy - uy * vx, dot = ux * vx + uy * vy;
      if (dot > 0.0f && std::abs(cross) <= 1e-6f * std::hypot(ux, uy) * std::hypot(vx, vy)) continue;
      p[kept++] = b;
    }
    if (p.size() > 1) p[kept++] = p.back();
    p.resize(kept);
  }
  if (p.size() < 2) return;
  if (p.size() < 3) closed = false;
  const std::size_t n = p.size();
  const float half_w = 0.5f * s.width_px;

  // Unit normal of segment i (from p[i] to p[i+1], wrapping when closed).
  const auto normal = [&](std::size_t i) {
    const Px a = p[i], b = p[(i + 1) % n];
    const float len = std::hypot(b.x - a.x, b.y - a.y);
    return Px{-(b.y - a.y) / len, (b.x - a.x) / len};
  };
  // Splits at turns too sharp to mitre; each piece gets its own mitred strip, the split points a
  // round join.
  std::vector<Px> piece{p[0]}, off{closed ? Px{} : normal(0)};
  Px first_off = off[0];  // closed outlines: the mitre at p[0], used again where they close
  std::vector<std::size_t> sharp;
  const auto flush = [&](bool piece_closed) {
    if (piece.size() >= 2) strip(out, piece, off, piece_closed, half_w, s.colour, feather);
  };
  for (std::size_t i = closed ? 0 : 1; i < n; ++i) {
    const Px n0 = normal((i + n - 1) % n);
    if (!closed && i + 1 == n) {  // the open end: a butt end square to the last segment
      piece.push_back(p[i]);
      off.push_back(n0);
      break;
    }
    const Px n1 = normal(i);
    Px m{n0.x + n1.x, n0.y + n1.y};
    const float ml = std::hypot(m.x, m.y);
    float scale = kMiterLimit + 1.0f;  // a full turn back counts as sharp
    if (ml > 1e-6f) {
      m = {m.x / ml, m.y / ml};
      scale = 1.0f / (m.x * n1.x + m.y * n1.y);
    }
    if (closed && i == 0) {  // clamp rather than split the corner where the outline closes
      const float k = std::min(scale, kMiterLimit);
      first_off = off[0] = Px{m.x * k, m.y * k};
      continue;
    }
    if (scale > kMiterLimit) {
      piece.push_back(p[i]);
      off.push_back(n0);
      flush(false);
      sharp.push_back(i);
      piece = {p[i]};
      off = {n1};
      continue;
    }
    piece.push_back(p[i]);
    off.push_back(Px{m.x * scale, m.y * scale});
  }
  if (closed && sharp.empty()) {
    flush(true);
  } else if (closed) {  // the last piece runs back to p[0]
    piece.push_back(p[0]);
    off.push_back(first_off);
    flush(false);
  } else {
    flush(false);
  }
  for (std::size_t i : sharp) disc(out, p[i], half_w, s.colour, feather);
}

/// The grid as one 1 px quad per line (backends that cannot draw DrawKind::Grid in one go).
void grid(std::vector<Vertex>& out, const Shape& s) {
  if (s.points.size() < 2 || s.grid_cols <= 0 || s.grid_rows <= 0) return;
  const Px a = s.points[0], b = s.points[1];
  const double cw = static_cast<double>(b.x - a.x) / s.grid_cols, ch = static_cast<double>(b.y - a.y) / s.grid_rows;
  for (int k = 0; k <= s.grid_cols; ++k) {
    const float x = grid_edge_px(a.x, cw, k, b.x - 1.0f);
    quad(out, x, a.y, x + 1.0f, b.y, s.colour);
  }
  for (int k = 0; k <= s.grid_rows; ++k) {
    const float y = grid_edge_px(a.y, ch, k, b.y - 1.0f);
    quad(out, a.x, y, b.x, y + 1.0f, s.colour);
  }
}

}  // namespace

void tessellate(const Shape& s, std::vector<Vertex>& out, TessellateOptions opt) {
  switch (s.kind) {
    case DrawKind::Polygon:
      for (std::size_t i = 1; i + 1 < s.points.size(); ++i) tri(out, s.points[0], s.points[i], s.points[i + 1], s.colour);
      break;
    case DrawKind::Polyline: polyline(out, s, opt.feather); break;
    case DrawKind::Circle:
      if (!s.points.empty()) disc(out, s.points[0], s.radius_px, s.colour, opt.feather);
      break;
    case DrawKind::Text: break;  // composited onto the read-back frame (draw_texts, font.h)
    case DrawKind::Grid: grid(out, s); break;
  }
}

void tessellate(const Scene& scene, std::vector<Vertex>& out, TessellateOptions opt) {
  for (const Shape& s : scene.shapes) tessellate(s, out, opt);
}

}  // namespace dmiasim

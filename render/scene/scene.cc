#include "render/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "lattice/lattice.h"
#include "render/scene/font.h"

namespace dmiasim {

float grid_edge_px(float origin_px, double cell_px, int k, float last_px) {
  return std::min(std::floor(origin_px + static_cast<float>(k * cell_px) + 0.5f), last_px);
}

int Scene::count(Layer layer) const {
  return static_cast<int>(std::count_if(shapes.begin(), shapes.end(),
                                        [&](const Shape& s) { return s.layer == layer; }));
}

Rgba body_colour(const Palette& pal, MotionKind kind) {
  switch (kind) {
    case MotionKind::Static: return pal.body_static;
    case MotionKind::Velocity:
    case MotionKind::Waypoints: return pal.body_moving;
    case MotionKind::Dynamic: return pal.body_dynamic;
    case MotionKind::Crawler: return pal.body_crawler;
  }
  return pal.body_static;
}

std::string format_number(double v) {
  char buf[48];
  if (std::isfinite(v) && std::abs(v - std::round(v)) < 1e-6 && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", std::round(v) == 0.0 ? 0.0 : std::round(v));
  } else {
    std::snprintf(buf, sizeof buf, "%.1f", v);
  }
  return buf;
}

StatusParts status_parts(const Snapshot& snap) {
  char buf[256];
  StatusParts p;
  std::snprintf(buf, sizeof buf, "step %ld  t=%.2fs  c=%d  g=%d", snap.step, snap.time_s,
                snap.change_counter, snap.generations);
  p.head = buf;
  std::snprintf(buf, sizeof buf, "F=%s (d=%s t=%d b=%d)  R=%d", format_number(snap.cost.total).c_str(),
                format_number(snap.cost.distance).c_str(), snap.cost.turns, snap.cost.clearance,
                snap.danger.radius);
  p.tail = buf;
  if (!snap.planner.empty()) p.tail += "  " + snap.planner;
  std::snprintf(buf, sizeof buf, "  %.1f ms", snap.replan_ms);
  p.tail += buf;
  return p;
}

std::string status_line(const Snapshot& snap) {
  const StatusParts p = status_parts(snap);
  return p.head + "  " + p.tail;
}

namespace {

// Collects shapes in pixel space for one frame.
class Builder {
 public:
  Builder(const FrameLayout& layout, Scene& scene) : l_(layout), scene_(scene) {}

  /// Cell-aligned rectangle covering cells [x0, x1) x [y0, y1) (y up), its edges on whole
  /// pixels so that neighbouring cells meet without seams and need no antialiasing.
  void cell_rect(int x0, int y0, int x1, int y1, Rgba c, Layer layer) {
    rect(edge_x(x0), edge_y(y1), edge_x(x1), edge_y(y0), c, layer);
  }

  /// The pixel column where cell column x starts (x = lattice_w: the right edge).
  float edge_x(int x) const { return std::floor(static_cast<float>(x * l_.cell_w_px) + 0.5f); }
  /// The pixel row where cell row y ends below (y = 0: the map's bottom edge).
  float edge_y(int y) const { return std::floor(static_cast<float>((l_.lattice_h - y) * l_.cell_h_px) + 0.5f); }

  void rect(float x0, float y0, float x1, float y1, Rgba c, Layer layer) {
    Shape s;
    s.kind = DrawKind::Polygon;
    s.layer = layer;
    s.colour = c;
    s.points = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    scene_.shapes.push_back(std::move(s));
  }

  /// One rectangle per horizontal run of cells where mask is set (row-major from the bottom row),
  /// so overlapping translucent areas are never blended twice and big maps stay cheap.
  void cell_runs(const std::vector<std::uint8_t>& mask, Rgba c, Layer layer) {
    for (int y = 0; y < l_.lattice_h; ++y) {
      int x = 0;
      while (x < l_.lattice_w) {
        if (!mask[static_cast<std::size_t>(y * l_.lattice_w + x)]) {
          ++x;
          continue;
        }
        const int x0 = x;
        while (x < l_.lattice_w && mask[static_cast<std::size_t>(y * l_.lattice_w + x)]) ++x;
        cell_rect(x0, y, x, y + 1, c, layer);
      }
    }
  }

  void polyline(std::vector<Px> pts, float width_px, bool closed, Rgba c, Layer layer) {
    if (pts.size() < 2) return;
    Shape s;
    s.kind = DrawKind::Polyline;
    s.layer = layer;
    s.colour = c;
    s.points = std::move(pts);
    s.width_px = width_px;
    s.closed = closed;
    scene_.shapes.push_back(std::move(s));
  }

  /// A dashed line: dash_px of ink, gap_px of nothing, continuing across vertices.
  void dashed(const std::vector<Px>& pts, float width_px, float dash_px, float gap_px, Rgba c,
              Layer layer) {
    if (pts.size() < 2) return;
    std::vector<Px> cur{pts[0]};
    bool ink = true;
    float left = dash_px;  // pixels left in the current dash or gap
    for (std::size_t i = 1; i < pts.size(); ++i) {
      Px a = pts[i - 1];
      const Px b = pts[i];
      float seg = std::hypot(b.x - a.x, b.y - a.y);
      while (seg > left) {
        const float t = left / seg;
        const Px m{a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t};
        if (ink) {
          cur.push_back(m);
          polyline(std::move(cur), width_px, false, c, layer);
          cur.clear();
        } else {
          cur = {m};
        }
        ink = !ink;
        seg -= left;
        left = ink ? dash_px : gap_px;
        a = m;
      }
      left -= seg;
      if (ink) cur.push_back(b);
    }
    if (ink) polyline(std::move(cur), width_px, false, c, layer);
  }

  void disc(Px centre, float radius_px, Rgba c, Layer layer) {
    Shape s;
    s.kind = DrawKind::Circle;
    s.layer = layer;
    s.colour = c;
    s.points = {centre};
    s.radius_px = radius_px;
    scene_.shapes.push_back(std::move(s));
  }

  void polygon(std::vector<Px> pts, Rgba c, Layer layer) {
    if (pts.size() < 3) return;
    Shape s;
    s.kind = DrawKind::Polygon;
    s.layer = layer;
    s.colour = c;
    s.points = std::move(pts);
    scene_.shapes.push_back(std::move(s));
  }

  void text(Px top_left, std::string str, float text_px, Rgba c, Layer layer) {
    Shape s;
    s.kind = DrawKind::Text;
    s.layer = layer;
    s.colour = c;
    s.points = {top_left};
    s.text = std::move(str);
    s.text_px = text_px;
    scene_.shapes.push_back(std::move(s));
  }

  Px centre_px(Cell c) const {
    return {static_cast<float>((c.x + 0.5) * l_.cell_w_px),
            static_cast<float>(l_.map_height_px - (c.y + 0.5) * l_.cell_h_px)};
  }

  std::vector<Px> centres(const Path& p) const {
    std::vector<Px> out;
    out.reserve(p.size());
    for (Cell c : p) out.push_back(centre_px(c));
    return out;
  }

 private:
  const FrameLayout& l_;
  Scene& scene_;
};

Rgba with_alpha(Rgba c, std::uint8_t a) {
  c.a = a;
  return c;
}

std::vector<Px> circle_points(Px c, float r, int n) {
  std::vector<Px> pts;
  pts.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    pts.push_back({c.x + r * static_cast<float>(std::cos(a)), c.y - r * static_cast<float>(std::sin(a))});
  }
  return pts;
}

}  // namespace

Scene build_scene(const Model& model, const Snapshot& snap, FrameSize size, const Palette& pal) {
  Lattice fallback;
  const Lattice* lat = snap.lattice;
  if (lat == nullptr) {
    fallback = Lattice(std::max(1, model.width), std::max(1, model.height), model.cell_m);
    for (int i = 0; i < fallback.size() && i < static_cast<int>(model.static_blocked.size()); ++i) {
      if (model.static_blocked[static_cast<std::size_t>(i)]) fallback.set_static(fallback.cell(i), true);
    }
    lat = &fallback;
  }
  const FrameLayout l = make_layout(size, lat->width(), lat->height(), lat->cell_m());
  const float cell_px = static_cast<float>(std::min(l.cell_w_px, l.cell_h_px));
  const float px_per_m = static_cast<float>(l.cell_w_px / l.cell_m);

  Scene scene;
  scene.width_px = l.width_px;
  scene.height_px = l.height_px;
  scene.background = pal.background;  // the backend's clear colour: Layer::Background
  Builder b(l, scene);

  // Static map cells, then the cells moving bodies occupy now.
  {
    const auto n = static_cast<std::size_t>(lat->size());
    std::vector<std::uint8_t> stat(n), moving(n);
    for (int i = 0; i < lat->size(); ++i) {
      stat[static_cast<std::size_t>(i)] = lat->is_static(i) ? 1 : 0;
      moving[static_cast<std::size_t>(i)] = (lat->occupied(i) && !lat->is_static(i)) ? 1 : 0;
    }
    b.cell_runs(stat, pal.static_cell, Layer::StaticCells);
    b.cell_runs(moving, pal.moving_cell, Layer::MovingCells);
  }

  // Grid lines on cell borders, only where a cell is at least 6 px: one pixel wide, on the
  // same whole-pixel edges as the cells. One shape: the GL backend draws it as a single quad.
  if (cell_px >= 6.0f) {
    Shape grid;
    grid.kind = DrawKind::Grid;
    grid.layer = Layer::Grid;
    grid.colour = pal.grid;
    grid.points = {{0.0f, 0.0f}, {static_cast<float>(l.width_px), static_cast<float>(l.map_height_px)}};
    grid.grid_cols = l.lattice_w;
    grid.grid_rows = l.lattice_h;
    scene.shapes.push_back(std::move(grid));
  }

  // Definition 3: the danger area of point (x0, y0) is every cell with x0-R < x < x0+R and
  // y0-R < y < y0+R; drawn as the union of those squares.
  const int radius = snap.danger.radius;
  if (radius > 0 && !snap.danger.points.empty()) {
    std::vector<std::uint8_t> area(static_cast<std::size_t>(lat->size()), 0);
    for (Cell p : snap.danger.points) {
      for (int y = std::max(0, p.y - radius + 1); y <= std::min(l.lattice_h - 1, p.y + radius - 1); ++y) {
        for (int x = std::max(0, p.x - radius + 1); x <= std::min(l.lattice_w - 1, p.x + radius - 1); ++x) {
          area[static_cast<std::size_t>(y * l.lattice_w + x)] = 1;
        }
      }
    }
    b.cell_runs(area, pal.danger_area, Layer::DangerArea);
  }

  // Start (green) and goal (red) cells.
  if (lat->inside(snap.start)) b.cell_rect(snap.start.x, snap.start.y, snap.start.x + 1, snap.start.y + 1, pal.start, Layer::Endpoints);
  if (lat->inside(snap.goal)) b.cell_rect(snap.goal.x, snap.goal.y, snap.goal.x + 1, snap.goal.y + 1, pal.goal, Layer::Endpoints);

  // The robot's trail, thin.
  {
    std::vector<Px> trail;
    trail.reserve(snap.trail_m.size());
    for (const Vec2& p : snap.trail_m) trail.push_back(l.to_px(p));
    b.polyline(std::move(trail), std::max(1.5f, 0.12f * cell_px), false, pal.trail, Layer::Trail);
  }

  // The old memory cell: faded and dashed through cell centres.
  b.dashed(b.centres(snap.old_path), std::max(1.5f, 0.18f * cell_px), std::max(4.0f, 0.5f * cell_px),
           std::max(3.0f, 0.3f * cell_px), pal.old_path, Layer::OldPath);

  // True outlines of the bodies that are not burnt into the static map.
  const float edge_px = std::max(1.5f, 0.08f * cell_px);
  for (const BodySnapshot& body : snap.bodies) {
    if (body.fixed || !body.present) continue;
    const Rgba c = body_colour(pal, body.motion);
    const Rgba fill = with_alpha(c, pal.body_fill_alpha);
    for (const auto& piece : body.outline.polygons_m) {
      std::vector<Px> pts;
      pts.reserve(piece.size());
      for (const Vec2& p : piece) pts.push_back(l.to_px(p));
      b.polygon(pts, fill, Layer::Bodies);
      b.polyline(std::move(pts), edge_px, true, c, Layer::Bodies);
    }
    const auto& centres = body.outline.circle_centres_m;
    const auto& radii = body.outline.circle_radii_m;
    for (std::size_t i = 0; i < centres.size() && i < radii.size(); ++i) {
      const Px cp = l.to_px(centres[i]);
      const float r = static_cast<float>(radii[i]) * px_per_m;
      b.disc(cp, r, fill, Layer::Bodies);
      const int n = std::clamp(static_cast<int>(std::ceil(r)), 16, 96);
      b.polyline(circle_points(cp, r, n), edge_px, true, c, Layer::Bodies);
    }
  }

  // The new memory cell: bold.
  if (snap.path.size() == 1) {
    b.disc(b.centre_px(snap.path[0]), std::max(1.0f, 0.15f * cell_px), pal.path, Layer::NewPath);
  } else {
    b.polyline(b.centres(snap.path), std::max(2.0f, 0.3f * cell_px), false, pal.path, Layer::NewPath);
  }

  // Danger points (the path cells found occupied).
  for (Cell p : snap.danger.points) {
    if (lat->inside(p)) b.disc(b.centre_px(p), std::max(2.5f, 0.3f * cell_px), pal.danger_point, Layer::DangerPoints);
  }

  // The robot: a disc of its radius with a darker rim.
  {
    const Px rp = l.to_px(snap.robot_m);
    const float r = std::max(2.0f, static_cast<float>(snap.robot_radius_m) * px_per_m);
    b.disc(rp, r, pal.robot_edge, Layer::Robot);
    b.disc(rp, std::max(1.0f, r - std::max(1.0f, 0.2f * r)), pal.robot, Layer::Robot);
  }

  // The strip: the status line on the left (two lines in narrow frames), the scale bar on the
  // right of the first line.
  {
    const float s = static_cast<float>(text_pixel_px(l.width_px));
    const int lines = text_lines(l.width_px);
    const float top = static_cast<float>(l.map_height_px);
    b.rect(0.0f, top, static_cast<float>(l.width_px), static_cast<float>(l.height_px), pal.strip, Layer::Strip);
    const float margin = 2.0f * s;
    const float text_top = top + 2.0f * s;
    const float line_px = static_cast<float>(font::kLineHeight) * s;

    const double bar_m = nice_length_m(0.15 * l.lattice_w * l.cell_m);
    const float bar_px = static_cast<float>(bar_m) * px_per_m;
    const std::string label = format_number(bar_m) + " m";
    const float label_px = static_cast<float>(font::text_width(label)) * s;
    const float bar_right = static_cast<float>(l.width_px) - margin - label_px - 2.0f * s;
    const float bar_left = bar_right - bar_px;
    const float bar_mid = text_top + 3.5f * s;
    b.rect(bar_left, bar_mid - 0.5f * s, bar_right, bar_mid + 0.5f * s, pal.text, Layer::Overlay);
    b.rect(bar_left, bar_mid - 2.5f * s, bar_left + s, bar_mid + 2.5f * s, pal.text, Layer::Overlay);
    b.rect(bar_right - s, bar_mid - 2.5f * s, bar_right, bar_mid + 2.5f * s, pal.text, Layer::Overlay);
    b.text({bar_right + 2.0f * s, text_top}, label, s, pal.text, Layer::Overlay);

    // Whole font pixels when the text fits; otherwise shrunk (to at most a quarter) as a last resort.
    const StatusParts parts = status_parts(snap);
    std::vector<std::string> rows;
    if (lines == 1) rows = {parts.head + "  " + parts.tail}; else rows = {parts.head, parts.tail};
    float tp = s;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const float room_px = (i == 0 ? bar_left - margin : static_cast<float>(l.width_px)) - 2.0f * margin;
      tp = std::min(tp, room_px / static_cast<float>(font::text_width(rows[i])));
    }
    tp = std::max(0.25f, tp);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      b.text({margin, text_top + static_cast<float>(i) * line_px}, rows[i], tp, pal.text, Layer::Overlay);
    }
  }

  std::stable_sort(scene.shapes.begin(), scene.shapes.end(),
                   [](const Shape& a, const Shape& c) { return a.layer < c.layer; });
  return scene;
}

}  // namespace dmiasim

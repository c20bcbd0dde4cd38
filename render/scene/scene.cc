#include "render/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "lattice/lattice.h"
#include "planner/factory.h"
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
  const ObstacleKind& k = obstacle_kind(kind);
  if (const auto it = pal.body_kinds.find(k.name); it != pal.body_kinds.end()) return it->second;
  return Rgba{k.colour[0], k.colour[1], k.colour[2], k.colour[3]};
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

double fade_factor(long event_age_steps) {
  if (event_age_steps <= 0) return 1.0;
  return std::max(kFadeFloor, 1.0 - (1.0 - kFadeFloor) * static_cast<double>(event_age_steps) / kFadeSteps);
}

std::string radius_label(const Snapshot& snap) {
  if (planner_draws_danger_area(snap.planner)) {
    // Definition 3's R (the danger area drawn); the planner may have widened it to find a path.
    const int r = snap.danger.radius > 0 ? snap.danger.radius : snap.radius_used;
    std::string s = "R = " + std::to_string(r);
    if (snap.radius_used > r) s += " (widened to " + std::to_string(snap.radius_used) + ")";
    return s;
  }
  return "";
}

std::vector<std::string> status_items(const Snapshot& snap) {
  char buf[96];
  std::vector<std::string> items;
  items.push_back("step " + std::to_string(snap.step));
  std::snprintf(buf, sizeof buf, "time %.2f s", snap.time_s);
  items.emplace_back(buf);
  items.push_back("danger signals " + std::to_string(snap.danger_signals));
  items.push_back("generations " + std::to_string(snap.generations));
  if (!snap.planner.empty()) items.push_back("planner " + snap.planner);
  if (std::string r = radius_label(snap); !r.empty()) items.push_back(std::move(r));
  if (snap.show_wall_time) {
    std::snprintf(buf, sizeof buf, "replan %.1f ms", snap.replan_ms);
    items.emplace_back(buf);
  }
  return items;
}

std::vector<std::string> cost_items(const Snapshot& snap) {
  std::vector<std::string> items;
  if (snap.has_path) {
    const CostWeights& w = snap.weights;
    // Two different F: the plan's (what the robot would drive from here) and the executed path's so
    // far (what summary.json's executed F ends at); each is named so neither is read as the other.
    items.push_back("plan F = w_d*distance + w_t*turns + w_c*clearance");
    // B: the cells next to an obstacle, plus the inflation band's share where there is a band.
    std::string b_term = std::to_string(snap.cost.clearance);
    if (snap.cost.banded) {
      b_term.insert(0, "(");
      b_term.append(" + ");
      b_term.append(format_number(snap.cost.band));
      b_term.append(")");
    }
    items.push_back("= " + format_number(w.distance) + "*" + format_number(snap.cost.distance) + " + " +
                    format_number(w.turn) + "*" + std::to_string(snap.cost.turns) + " + " +
                    format_number(w.clearance) + "*" + b_term + " = " +
                    format_number(snap.cost.total));
  } else if (snap.plan_status == "infeasible") {
    items.emplace_back("no feasible path (the latest plan's best is infeasible)");
  } else if (snap.event_step >= 0) {
    items.emplace_back("no path (the latest plan found none)");
  }
  // The driven path's F beside the plan's: two different numbers, each named.
  if (snap.event_step >= 0) items.push_back("executed F so far = " + format_number(snap.executed.total));
  if (snap.waiting) {
    items.push_back("robot waiting (" + std::to_string(snap.wait_steps) + (snap.wait_steps == 1 ? " step)" : " steps)"));
  }
  return items;
}

namespace {
std::string joined(const std::vector<std::string>& items, const char* sep) {
  std::string out;
  for (const std::string& i : items) out += (out.empty() ? "" : sep) + i;
  return out;
}
}  // namespace

std::string status_line(const Snapshot& snap) { return joined(status_items(snap), "   "); }

std::string cost_line(const Snapshot& snap) {
  std::vector<std::string> items = cost_items(snap);
  // The formula and its numbers read as one sentence.
  if (snap.has_path && items.size() >= 2) {
    items[0] += " " + items[1];
    items.erase(items.begin() + 1);
  }
  return joined(items, "   ");
}

std::vector<std::vector<Vec2>> outline_loops(const std::vector<std::vector<Vec2>>& pieces) {
  struct Edge {
    Vec2 a, b;
    bool inner = false;
  };
  std::vector<Edge> edges;
  for (const auto& piece : pieces) {
    if (piece.size() < 3) continue;
    double area2 = 0.0;  // counter-clockwise pieces, so that a shared edge runs both ways
    for (std::size_t i = 0; i < piece.size(); ++i) {
      const Vec2& p = piece[i];
      const Vec2& q = piece[(i + 1) % piece.size()];
      area2 += p.x() * q.y() - q.x() * p.y();
    }
    for (std::size_t i = 0; i < piece.size(); ++i) {
      Vec2 a = piece[i], b = piece[(i + 1) % piece.size()];
      if (area2 < 0) std::swap(a, b);
      edges.push_back({a, b});
    }
  }
  double scale = 0.0;
  for (const Edge& e : edges) scale = std::max({scale, std::abs(e.a.x()), std::abs(e.a.y())});
  const double eps = 1e-6 * std::max(1.0, scale);  // Box2D keeps floats: shared corners agree to ~1e-7
  const auto same = [eps](const Vec2& p, const Vec2& q) { return (p - q).cwiseAbs().maxCoeff() <= eps; };
  for (std::size_t i = 0; i < edges.size(); ++i) {
    for (std::size_t j = i + 1; j < edges.size(); ++j) {
      if (!edges[j].inner && !edges[i].inner && same(edges[i].a, edges[j].b) && same(edges[i].b, edges[j].a)) {
        edges[i].inner = edges[j].inner = true;
      }
    }
  }
  std::vector<std::vector<Vec2>> loops;
  std::vector<bool> used(edges.size(), false);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (used[i] || edges[i].inner) continue;
    std::vector<Vec2> loop{edges[i].a};
    used[i] = true;
    Vec2 end = edges[i].b;
    while (!same(end, loop.front())) {
      std::size_t next = edges.size();
      for (std::size_t j = 0; j < edges.size(); ++j) {
        if (!used[j] && !edges[j].inner && same(edges[j].a, end)) {
          next = j;
          break;
        }
      }
      if (next == edges.size()) break;  // an open chain (pieces meeting at a T): drawn open
      loop.push_back(end);
      used[next] = true;
      end = edges[next].b;
    }
    if (!same(end, loop.front())) loop.push_back(end);
    loops.push_back(std::move(loop));
  }
  return loops;
}

void draw_texts(const Scene& scene, image::Raster& img) {
  for (const Shape& s : scene.shapes) {
    if (s.kind != DrawKind::Text || s.points.empty()) continue;
    font::draw_text(img, s.points[0].x, s.points[0].y, s.text, static_cast<int>(s.text_px), s.colour);
  }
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

namespace {

/// A legend entry: a small picture of what a colour means, and its name.
enum class Swatch { Square, Line, Dashed, Dot, Ring, Outline };
struct LegendEntry {
  Swatch swatch;
  Rgba colour;
  std::string label;
};

std::vector<LegendEntry> legend_entries(const Model& model, const Snapshot& snap, const Palette& pal) {
  std::vector<LegendEntry> e = {
      {Swatch::Dot, pal.robot, "robot"},
      {Swatch::Ring, pal.waiting, "waiting"},
      {Swatch::Line, pal.path, "path (memory cell)"},
      {Swatch::Dashed, pal.old_path, "old path"},
      {Swatch::Line, pal.trail, "trail"},
      {Swatch::Square, with_alpha(pal.danger_area, 110), "danger area"},
      {Swatch::Dot, pal.danger_point, "danger point"},
      {Swatch::Square, pal.moving_cell, "moving obstacle"},
      {Swatch::Square, pal.static_cell, "static map"},
      {Swatch::Square, pal.start, "start"},
      {Swatch::Square, pal.goal, "goal"},
  };
  if (!snap.held.empty()) e.push_back({Swatch::Dashed, pal.held_path, "infeasible best (kept, not driven)"});
  if (std::find(model.unknown.begin(), model.unknown.end(), 1) != model.unknown.end()) {
    e.push_back({Swatch::Square, pal.unknown_cell, model.spec.map.unknown_free ? "unknown (free)" : "unknown"});
  }
  if (snap.lattice != nullptr && snap.lattice->footprint().size() > 1) {
    e.push_back({Swatch::Square, with_alpha(pal.footprint_band, 150), "robot radius"});
  }
  if (!model.inflation.empty()) e.push_back({Swatch::Square, with_alpha(pal.inflation_band, 140), "inflation"});
  if (snap.sensor_range_m > 0.0) {
    e.push_back({Swatch::Ring, pal.sensor, "sensor range"});
    e.push_back({Swatch::Square, with_alpha(pal.unseen_cell, 140), "unseen obstacle"});
  }
  return e;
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
  const Lattice* seen = snap.perceived != nullptr && snap.perceived->size() == lat->size() ? snap.perceived : nullptr;
  const FrameLayout l = make_layout(size, lat->width(), lat->height(), lat->cell_m());
  const float cell_px = static_cast<float>(std::min(l.cell_w_px, l.cell_h_px));
  const float px_per_m = static_cast<float>(l.cell_w_px / l.cell_m);
  const double fade = fade_factor(snap.event_age_steps);
  const auto faded = [fade](Rgba c) { return with_alpha(c, static_cast<std::uint8_t>(std::lround(c.a * fade))); };

  Scene scene;
  scene.width_px = l.width_px;
  scene.height_px = l.height_px;
  scene.background = pal.background;  // the backend's clear colour: Layer::Background
  Builder b(l, scene);

  // Static map cells, then the cells moving bodies occupy now: those the robot sees, and (with a
  // sensor range) those it cannot see in grey.
  {
    const auto n = static_cast<std::size_t>(lat->size());
    const bool has_unknown = model.unknown.size() == n;
    const bool has_inflation = model.inflation.size() == n;
    const bool has_footprint = lat->footprint().size() > 1;
    std::vector<std::uint8_t> stat(n), moving(n), unseen(n), unknown, band, cost_hi, cost_mid, cost_lo;
    if (has_unknown) unknown.assign(n, 0);
    if (has_footprint) band.assign(n, 0);
    if (has_inflation) {
      cost_hi.assign(n, 0);
      cost_mid.assign(n, 0);
      cost_lo.assign(n, 0);
    }
    for (int i = 0; i < lat->size(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      const bool is_unknown = has_unknown && model.unknown[k] != 0;
      // Unknown cells in their own grey whether they block or not; other static cells dark.
      stat[k] = lat->is_static(i) && !is_unknown ? 1 : 0;
      if (is_unknown) unknown[k] = 1;
      const bool dyn = lat->obstacle(i) && !lat->is_static(i);
      const bool visible = seen == nullptr || seen->obstacle(i);
      moving[k] = dyn && visible ? 1 : 0;
      unseen[k] = dyn && !visible ? 1 : 0;
      if (has_footprint && lat->inflated(i)) band[k] = 1;
      if (has_inflation && !lat->occupied(i) && model.inflation[k] != 0) {
        const int c = model.inflation[k];  // 0..252, in three shades
        (c > 168 ? cost_hi : c > 84 ? cost_mid : cost_lo)[k] = 1;
      }
    }
    if (has_inflation) {
      b.cell_runs(cost_lo, with_alpha(pal.inflation_band, static_cast<std::uint8_t>(pal.inflation_band.a / 3)), Layer::StaticCells);
      b.cell_runs(cost_mid, with_alpha(pal.inflation_band, static_cast<std::uint8_t>(2 * pal.inflation_band.a / 3)), Layer::StaticCells);
      b.cell_runs(cost_hi, pal.inflation_band, Layer::StaticCells);
    }
    if (has_footprint) b.cell_runs(band, pal.footprint_band, Layer::StaticCells);
    if (has_unknown) b.cell_runs(unknown, pal.unknown_cell, Layer::StaticCells);
    b.cell_runs(stat, pal.static_cell, Layer::StaticCells);
    b.cell_runs(moving, pal.moving_cell, Layer::MovingCells);
    b.cell_runs(unseen, pal.unseen_cell, Layer::MovingCells);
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
  // y0-R < y < y0+R; drawn as the union of those squares. The latest event's, fading on the
  // step frames after it.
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
    b.cell_runs(area, faded(pal.danger_area), Layer::DangerArea);
  }

  // Start (green) and goal (red) cells; on cells smaller than kMinEndpointPx, a square of that
  // side centred on the cell.
  auto endpoint = [&](Cell c, Rgba colour) {
    if (!lat->inside(c)) return;
    if (cell_px >= kMinEndpointPx) {
      b.cell_rect(c.x, c.y, c.x + 1, c.y + 1, colour, Layer::Endpoints);
      return;
    }
    const Px m = b.centre_px(c);
    const float h = 0.5f * kMinEndpointPx;
    b.rect(m.x - h, m.y - h, m.x + h, m.y + h, colour, Layer::Endpoints);
  };
  endpoint(snap.start, pal.start);
  endpoint(snap.goal, pal.goal);

  // The robot's trail, thin.
  {
    std::vector<Px> trail;
    trail.reserve(snap.trail_m.size());
    for (const Vec2& p : snap.trail_m) trail.push_back(l.to_px(p));
    b.polyline(std::move(trail), std::max(1.5f, 0.12f * cell_px), false, pal.trail, Layer::Trail);
  }

  // The old memory cell: faded and dashed through cell centres.
  b.dashed(b.centres(snap.old_path), std::max(1.5f, 0.18f * cell_px), std::max(4.0f, 0.5f * cell_px),
           std::max(3.0f, 0.3f * cell_px), faded(pal.old_path), Layer::OldPath);

  // True outlines of the bodies: the union's boundary (a concave body without the inner edges of
  // its convex pieces). Fixed bodies are burnt into the static map: their outline over their cells.
  const float edge_px = std::max(1.5f, 0.08f * cell_px);
  for (const BodySnapshot& body : snap.bodies) {
    if (!body.present) continue;
    const Layer layer = body.fixed ? Layer::StaticCells : Layer::Bodies;
    const Rgba c = body.fixed ? pal.static_outline : (body.seen ? body_colour(pal, body.motion) : pal.body_unseen);
    const Rgba fill = with_alpha(c, body.seen ? pal.body_fill_alpha : static_cast<std::uint8_t>(pal.body_fill_alpha / 2));
    const auto to_px = [&](const std::vector<Vec2>& pts_m) {
      std::vector<Px> pts;
      pts.reserve(pts_m.size());
      for (const Vec2& p : pts_m) pts.push_back(l.to_px(p));
      return pts;
    };
    if (!body.fixed) {
      for (const auto& piece : body.outline.polygons_m) b.polygon(to_px(piece), fill, layer);
    }
    for (const auto& loop : outline_loops(body.outline.polygons_m)) b.polyline(to_px(loop), edge_px, true, c, layer);
    const auto& centres = body.outline.circle_centres_m;
    const auto& radii = body.outline.circle_radii_m;
    for (std::size_t i = 0; i < centres.size() && i < radii.size(); ++i) {
      const Px cp = l.to_px(centres[i]);
      const float r = static_cast<float>(radii[i]) * px_per_m;
      if (!body.fixed) b.disc(cp, r, fill, layer);
      const int n = std::clamp(static_cast<int>(std::ceil(r)), 16, 96);
      b.polyline(circle_points(cp, r, n), edge_px, true, c, layer);
    }
  }

  // The new memory cell: bold.
  if (snap.path.size() == 1) {
    b.disc(b.centre_px(snap.path[0]), std::max(1.0f, 0.15f * cell_px), pal.path, Layer::NewPath);
  } else {
    b.polyline(b.centres(snap.path), std::max(2.0f, 0.3f * cell_px), false, pal.path, Layer::NewPath);
  }

  // The kept infeasible antibody (the next event's memory cell; the robot holds): dashed, bold.
  b.dashed(b.centres(snap.held), std::max(2.0f, 0.25f * cell_px), std::max(4.0f, 0.6f * cell_px),
           std::max(3.0f, 0.35f * cell_px), pal.held_path, Layer::NewPath);

  // Danger points (the path cells found occupied), fading with the area.
  for (Cell p : snap.danger.points) {
    if (lat->inside(p)) b.disc(b.centre_px(p), std::max(2.5f, 0.3f * cell_px), faded(pal.danger_point), Layer::DangerPoints);
  }

  // The sensor range: what the robot can see of moving obstacles.
  const Px rp = l.to_px(snap.robot_m);
  if (snap.sensor_range_m > 0.0) {
    const float r = static_cast<float>(snap.sensor_range_m) * px_per_m;
    b.polyline(circle_points(rp, r, std::clamp(static_cast<int>(std::ceil(r / 2)), 24, 256)),
               std::max(1.5f, 0.06f * cell_px), true, pal.sensor, Layer::Sensor);
  }

  // The robot: a disc of its radius with a darker rim; an amber ring while it waits.
  {
    const float r = std::max(kMinRobotRadiusPx, static_cast<float>(snap.robot_radius_m) * px_per_m);
    if (snap.waiting) b.disc(rp, r + std::max(2.0f, 0.35f * r), pal.waiting, Layer::Robot);
    b.disc(rp, r, pal.robot_edge, Layer::Robot);
    b.disc(rp, std::max(1.0f, r - std::max(1.0f, 0.2f * r)), pal.robot, Layer::Robot);
  }

  // The strip: the status line (the scale bar at its right), the cost line, the legend. Items
  // flow left to right and wrap onto the next line; when they need more than kStripLines lines
  // the text gets smaller, pixel by pixel.
  {
    const float top = static_cast<float>(l.map_height_px);
    b.rect(0.0f, top, static_cast<float>(l.width_px), static_cast<float>(l.height_px), pal.strip, Layer::Strip);
    const float margin = static_cast<float>(text_margin_px(l.width_px));
    const float right = static_cast<float>(l.width_px) - margin;
    const int lines_room = std::max(1, static_cast<int>((static_cast<float>(l.strip_px) - 2.0f * margin)));

    struct Item {
      std::string text;
      const LegendEntry* legend = nullptr;
      bool new_block = false;  // starts a new line
      bool alert = false;
    };
    const std::vector<LegendEntry> legend = legend_entries(model, snap, pal);
    std::vector<Item> items;
    bool first = true;
    for (std::string& t : status_items(snap)) {
      items.push_back({std::move(t), nullptr, first, false});
      first = false;
    }
    first = true;
    for (std::string& t : cost_items(snap)) {
      const bool alert = t.rfind("no ", 0) == 0 || t.rfind("robot waiting", 0) == 0;
      items.push_back({std::move(t), nullptr, first, alert});
      first = false;
    }
    first = true;
    for (const LegendEntry& e : legend) {
      items.push_back({e.label, &e, first, false});
      first = false;
    }

    const double bar_m = nice_length_m(0.15 * l.lattice_w * l.cell_m);
    const float bar_px = static_cast<float>(bar_m) * px_per_m;
    const std::string bar_label = format_number(bar_m) + " m";

    // Positions of the items at text size `sz`: returns the lines used.
    struct Placed {
      float x = 0;
      int line = 0;
    };
    std::vector<Placed> placed(items.size());
    const auto flow = [&](int sz, float bar_room) {
      const float gap = static_cast<float>(sz);  // between items
      const float sw = 1.4f * static_cast<float>(sz);  // a legend swatch
      float x = margin;
      int line = 0;
      bool any = false;
      for (std::size_t i = 0; i < items.size(); ++i) {
        const float w = static_cast<float>(font::measure_px(items[i].text, sz)) +
                        (items[i].legend != nullptr ? sw + 0.4f * static_cast<float>(sz) : 0.0f);
        const float limit = line == 0 ? right - bar_room : right;
        if (any && (items[i].new_block || x + w > limit)) {
          ++line;
          x = margin;
        }
        placed[i] = {x, line};
        x += w + gap;
        any = true;
      }
      return line + 1;
    };
    int sz = text_size_px(l.width_px);
    const auto bar_room_at = [&](int z) {
      return bar_px + static_cast<float>(font::measure_px(bar_label, z)) + 3.0f * static_cast<float>(z);
    };
    while (sz > 5 && (flow(sz, bar_room_at(sz)) > kStripLines ||
                      kStripLines * font::line_px(sz) > lines_room)) {
      --sz;
    }
    flow(sz, bar_room_at(sz));
    const float line_h = static_cast<float>(font::line_px(sz));
    const float fz = static_cast<float>(sz);
    const float text_top = top + margin;

    // The scale bar at the right end of the first line.
    {
      const float label_w = static_cast<float>(font::measure_px(bar_label, sz));
      const float bar_right = right - label_w - 0.5f * fz;
      const float bar_left = bar_right - bar_px;
      const float mid = text_top + 0.5f * line_h;
      const float t = std::max(1.0f, std::round(fz / 12.0f));
      b.rect(bar_left, std::round(mid - 0.5f * t), bar_right, std::round(mid - 0.5f * t) + t, pal.text, Layer::Overlay);
      b.rect(bar_left, std::round(mid - 0.3f * fz), bar_left + t, std::round(mid + 0.3f * fz), pal.text, Layer::Overlay);
      b.rect(bar_right - t, std::round(mid - 0.3f * fz), bar_right, std::round(mid + 0.3f * fz), pal.text, Layer::Overlay);
      b.text({bar_right + 0.5f * fz, text_top}, bar_label, fz, pal.text, Layer::Overlay);
    }

    for (std::size_t i = 0; i < items.size(); ++i) {
      float x = placed[i].x;
      const float y = text_top + static_cast<float>(placed[i].line) * line_h;
      if (y + line_h > static_cast<float>(l.height_px) + 0.5f) break;  // the smallest text still overflows
      if (const LegendEntry* e = items[i].legend) {
        const float sw = 1.4f * fz, cy = y + 0.55f * line_h, h = 0.7f * fz;
        switch (e->swatch) {
          case Swatch::Square:
            b.rect(std::round(x), std::round(cy - 0.5f * h), std::round(x + sw), std::round(cy + 0.5f * h), e->colour, Layer::Overlay);
            break;
          case Swatch::Line:
            b.polyline({{x, cy}, {x + sw, cy}}, std::max(1.5f, 0.2f * fz), false, e->colour, Layer::Overlay);
            break;
          case Swatch::Dashed:
            b.dashed({{x, cy}, {x + sw, cy}}, std::max(1.5f, 0.15f * fz), 0.4f * sw, 0.2f * sw, e->colour, Layer::Overlay);
            break;
          case Swatch::Dot: b.disc({x + 0.5f * sw, cy}, 0.35f * fz, e->colour, Layer::Overlay); break;
          case Swatch::Ring:
          case Swatch::Outline:
            b.polyline(circle_points({x + 0.5f * sw, cy}, 0.35f * fz, 24), std::max(1.5f, 0.12f * fz), true, e->colour,
                       Layer::Overlay);
            break;
        }
        x += sw + 0.4f * fz;
      }
      b.text({x, y}, items[i].text, fz, items[i].alert ? pal.alert : pal.text, Layer::Overlay);
    }
  }

  std::stable_sort(scene.shapes.begin(), scene.shapes.end(),
                   [](const Shape& a, const Shape& c) { return a.layer < c.layer; });
  return scene;
}

}  // namespace dmiasim

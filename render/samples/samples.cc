#include "render/samples/samples.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/rng.h"

namespace dmiasim::samples {
namespace {

SampleFrame empty(int w, int h, double cell_m) {
  SampleFrame f;
  f.model.width = w;
  f.model.height = h;
  f.model.cell_m = cell_m;
  f.model.spec.width = w;
  f.model.spec.height = h;
  f.model.spec.cell_m = cell_m;
  f.model.static_blocked.assign(static_cast<std::size_t>(w * h), 0);
  f.lattice = std::make_unique<Lattice>(w, h, cell_m);
  f.snap.lattice = f.lattice.get();
  f.snap.robot_radius_m = 0.3 * cell_m;
  return f;
}

void block(SampleFrame& f, Cell c) {
  f.model.static_blocked[static_cast<std::size_t>(f.lattice->index(c))] = 1;
  f.lattice->set_static(c, true);
}

/// An axis-aligned box body (one convex piece) centred at c_m, rotated by angle_rad.
BodySnapshot box_body(std::string id, MotionKind kind, Vec2 c_m, double hw_m, double hh_m, double angle_rad) {
  BodySnapshot b;
  b.id = std::move(id);
  b.motion = kind;
  const double ca = std::cos(angle_rad), sa = std::sin(angle_rad);
  std::vector<Vec2> piece;
  for (const Vec2& corner : {Vec2(-hw_m, -hh_m), Vec2(hw_m, -hh_m), Vec2(hw_m, hh_m), Vec2(-hw_m, hh_m)}) {
    piece.push_back(c_m + Vec2(ca * corner.x() - sa * corner.y(), sa * corner.x() + ca * corner.y()));
  }
  b.outline.polygons_m.push_back(std::move(piece));
  return b;
}

/// Marks the lattice cells whose centres lie inside a body's pieces or circles as dynamic.
void occupy(SampleFrame& f, const BodySnapshot& b) {
  const Lattice& lat = *f.lattice;
  for (int i = 0; i < lat.size(); ++i) {
    const Vec2 p = lat.centre(lat.cell(i));
    bool inside = false;
    for (const auto& piece : b.outline.polygons_m) {
      bool all_left = true;
      for (std::size_t k = 0; k < piece.size(); ++k) {
        const Vec2 a = piece[k], c = piece[(k + 1) % piece.size()];
        if ((c - a).x() * (p - a).y() - (c - a).y() * (p - a).x() < 0) all_left = false;
      }
      inside = inside || all_left;
    }
    for (std::size_t k = 0; k < b.outline.circle_centres_m.size(); ++k) {
      inside = inside || (p - b.outline.circle_centres_m[k]).norm() < b.outline.circle_radii_m[k];
    }
    if (inside && !lat.is_static(i)) f.lattice->add_dynamic(i);
  }
}

void fill_status(Snapshot& s, long step, int c, int g, const char* planner, double ms) {
  s.step = step;
  s.time_s = 0.1 * static_cast<double>(step);
  s.is_event = true;
  s.change_counter = c;
  s.generations = g;
  s.planner = planner;
  s.replan_ms = ms;
  s.has_path = true;
  s.danger_signals = c - 1;
  s.event_step = step;
}

// The cells from `from` to `to` (both included, to.x >= from.x, to.y >= from.y) by unit steps that
// keep to the diagonal: x first (a step in x while x - from.x <= y - from.y) or y first.
std::vector<Cell> staircase(Cell from, Cell to, bool x_first) {
  std::vector<Cell> cells{from};
  Cell c = from;
  while (c != to) {
    const int dx = c.x - from.x, dy = c.y - from.y;
    const bool step_x = c.y == to.y || (c.x < to.x && (x_first ? dx <= dy : dx < dy));
    if (step_x) {
      ++c.x;
    } else {
      ++c.y;
    }
    cells.push_back(c);
  }
  return cells;
}

}  // namespace

SampleFrame tiny() {
  SampleFrame f = empty(4, 3, 1.0);
  block(f, {0, 0});
  BodySnapshot body = box_body("mover", MotionKind::Velocity, {2.5, 2.5}, 0.4, 0.4, 0.0);
  f.lattice->add_dynamic(f.lattice->index({2, 2}));
  f.snap.bodies.push_back(std::move(body));
  f.snap.start = {1, 0};
  f.snap.goal = {3, 1};
  f.snap.path = {{1, 0}, {1, 1}, {2, 1}, {3, 1}};
  f.snap.robot_m = f.lattice->centre({1, 0});
  f.snap.trail_m = {f.snap.robot_m};
  f.snap.cost = {3.0, 1, 2, 6.0};
  fill_status(f.snap, 0, 1, 0, "astar", 0.1);
  return f;
}

SampleFrame handmade() {
  SampleFrame f = empty(16, 12, 0.5);
  for (int y = 2; y < 10; ++y) block(f, {7, y});   // a wall with gaps at both ends
  for (int x = 11; x < 14; ++x) block(f, {x, 2});  // a fixed obstacle, burnt in
  BodySnapshot fixed = box_body("fixed", MotionKind::Static, {6.25, 1.25}, 0.75, 0.25, 0.0);
  fixed.fixed = true;
  f.snap.bodies.push_back(fixed);

  BodySnapshot mover = box_body("mover", MotionKind::Waypoints, {2.6, 4.1}, 0.6, 0.35, 0.4);
  BodySnapshot bouncer;
  bouncer.id = "ball";
  bouncer.motion = MotionKind::Dynamic;
  bouncer.outline.circle_centres_m = {{5.2, 4.9}};
  bouncer.outline.circle_radii_m = {0.55};
  BodySnapshot crawler;
  crawler.id = "snake";
  crawler.motion = MotionKind::Crawler;
  for (Cell c : {Cell{10, 8}, Cell{10, 7}, Cell{11, 7}, Cell{12, 7}}) {
    const Vec2 lo = f.lattice->centre(c) - Vec2(0.25, 0.25);
    crawler.outline.polygons_m.push_back({lo, lo + Vec2(0.5, 0), lo + Vec2(0.5, 0.5), lo + Vec2(0, 0.5)});
  }
  BodySnapshot hidden = box_body("later", MotionKind::Static, {7.0, 0.5}, 0.3, 0.3, 0.0);
  hidden.present = false;
  for (BodySnapshot* b : {&mover, &bouncer, &crawler}) {
    occupy(f, *b);
    f.snap.bodies.push_back(*b);
  }
  f.snap.bodies.push_back(hidden);

  f.snap.start = {1, 1};
  f.snap.goal = {14, 10};
  f.snap.old_path = {{3, 3}, {4, 4}, {5, 5}, {6, 6}, {7, 10}, {8, 10}, {9, 10}, {10, 10}, {11, 10}, {12, 10}, {13, 10}, {14, 10}};
  f.snap.path = {{3, 3}, {3, 4}, {3, 5}, {4, 6}, {5, 7}, {6, 8}, {6, 9}, {7, 10}, {8, 10}, {9, 10}, {10, 10}, {11, 10}, {12, 10}, {13, 10}, {14, 10}};
  f.snap.danger.points = {{5, 5}, {6, 6}};
  f.snap.danger.path_indices = {2, 3};
  f.snap.danger.radius = 3;
  f.snap.trail_m = {f.lattice->centre({1, 1}), f.lattice->centre({2, 2}), f.lattice->centre({3, 3})};
  f.snap.robot_m = f.lattice->centre({3, 3});
  f.snap.robot_radius_m = 0.15;
  f.snap.cost = {14.0, 3, 5, 22.0};
  fill_status(f.snap, 16, 3, 26, "dmia", 3.2);
  return f;
}

SampleFrame cluttered(int width, int height, int obstacles, std::uint64_t seed) {
  SampleFrame f = empty(width, height, 0.5);
  for (int x = 0; x < width; ++x) {
    block(f, {x, 0});
    block(f, {x, height - 1});
  }
  for (int y = 0; y < height; ++y) {
    block(f, {0, y});
    block(f, {width - 1, y});
  }
  Rng rng(seed, "render.samples");
  const MotionKind kinds[] = {MotionKind::Velocity, MotionKind::Waypoints, MotionKind::Dynamic, MotionKind::Crawler};
  for (int i = 0; i < obstacles; ++i) {
    const Vec2 c(rng.uniform() * (width - 6) * 0.5 + 1.5, rng.uniform() * (height - 6) * 0.5 + 1.5);
    const double hw = 0.4 + rng.uniform() * 1.6, hh = 0.4 + rng.uniform() * 1.6;
    if (i % 2 == 0) {  // static: burnt into the map
      const Cell lo = f.lattice->cell_at(c - Vec2(hw, hh)), hi = f.lattice->cell_at(c + Vec2(hw, hh));
      for (int y = std::max(1, lo.y); y <= std::min(height - 2, hi.y); ++y)
        for (int x = std::max(1, lo.x); x <= std::min(width - 2, hi.x); ++x) block(f, {x, y});
    } else {
      std::string id = "o";  // appended, not "o" + ...: GCC 12's -Wrestrict false positive
      id.append(std::to_string(i));
      BodySnapshot b = box_body(id, kinds[(i / 2) % 4], c, hw, hh, rng.uniform() * std::numbers::pi);
      occupy(f, b);
      f.snap.bodies.push_back(std::move(b));
    }
  }
  // A staircase path from near bottom-left to near top-right (it need not avoid the boxes), and the
  // old memory cell: the staircase that steps the other way first (on a square lattice, the path
  // mirrored about the diagonal). Both stay inside a lattice of any shape and end at the goal.
  f.snap.start = {2, 2};
  f.snap.goal = {width - 3, height - 3};
  f.snap.path = staircase(f.snap.start, f.snap.goal, true);
  f.snap.old_path = staircase(f.snap.start, f.snap.goal, false);
  const Cell c = f.snap.goal;
  const std::size_t mid = f.snap.path.size() / 2;
  f.snap.danger.points = {f.snap.path[mid], f.snap.path[mid + 2]};
  f.snap.danger.path_indices = {static_cast<int>(mid), static_cast<int>(mid + 2)};
  f.snap.danger.radius = 4;
  for (std::size_t i = 0; i < mid / 2; ++i) f.snap.trail_m.push_back(f.lattice->centre(f.snap.path[i]));
  f.snap.robot_m = f.snap.trail_m.empty() ? f.lattice->centre(c) : f.snap.trail_m.back();
  f.snap.cost = {static_cast<double>(f.snap.path.size() - 1), 40, 12, static_cast<double>(f.snap.path.size() + 51)};
  fill_status(f.snap, 120, 7, 33, "dmia", 4.7);
  return f;
}

}  // namespace dmiasim::samples

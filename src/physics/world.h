// The physics module: the only code that includes Box2D. It moves the obstacles (kinematic
// movers, dynamic bouncing bodies, crawlers, scheduled changes) and the kinematic robot through
// fixed time steps and reports which obstacles overlap the robot.
#pragma once

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "core/cell.h"
#include "lattice/rasterise.h"
#include "model/model.h"

namespace dmiasim {

/// An obstacle's outline in world metres, for rasterising and drawing.
struct BodyOutline {
  std::vector<std::vector<Vec2>> polygons_m;  ///< convex pieces (crawler: one square per cell)
  std::vector<Vec2> circle_centres_m;
  std::vector<double> circle_radii_m;
};

struct BodyState {
  bool present = true;
  Vec2 position_m = Vec2::Zero();
  double angle_rad = 0.0;
  /// The pose, presence or cells changed during the last step() (re-rasterise it).
  bool moved = true;
  std::vector<Cell> crawler_cells;  ///< crawlers only, head first
  /// The radius round position_m that holds the body at every angle (fixed); -1 for a crawler,
  /// whose crawler_cells are its shape.
  double reach_m = 0.0;
};

/// A box of lattice cells (width x height cells of side cell_m) that holds every cell a body in
/// state `b` (finite) overlaps, from the pose alone: more cells, never fewer. False when it holds
/// none (absent, or outside the lattice). Inline: the loop asks it for every moved body every step.
inline bool body_cell_box(const BodyState& b, double cell_m, int width, int height, CellBox& out) {
  if (!b.present) return false;
  int x0, y0, x1, y1;
  if (b.reach_m < 0.0) {
    if (b.crawler_cells.empty()) return false;
    x0 = x1 = b.crawler_cells.front().x;
    y0 = y1 = b.crawler_cells.front().y;
    for (const Cell c : b.crawler_cells) {
      x0 = std::min(x0, c.x), x1 = std::max(x1, c.x);
      y0 = std::min(y0, c.y), y1 = std::max(y1, c.y);
    }
  } else {
    // The disc round the origin that holds the outline, a micrometre wider against rounding; a
    // cell the disc only touches is taken in. Clamped to [-1, beyond] before converting (no int
    // overflow far outside); there truncation and floor() agree once negatives are cut to 0.
    const double r_m = b.reach_m + 1e-6, inv = 1.0 / cell_m;
    const double beyond = static_cast<double>(std::max(width, height)) + 1.0;
    auto to_cell = [&](double v_m) { return static_cast<int>(std::min(std::max(v_m * inv, -1.0), beyond)); };
    x0 = to_cell(b.position_m.x() - r_m), x1 = to_cell(b.position_m.x() + r_m);
    y0 = to_cell(b.position_m.y() - r_m), y1 = to_cell(b.position_m.y() + r_m);
  }
  out.x0 = std::max(x0, 0), out.y0 = std::max(y0, 0);
  out.x1 = std::min(x1, width - 1), out.y1 = std::min(y1, height - 1);
  return out.x0 <= out.x1 && out.y0 <= out.y1;
}

class PhysicsWorld {
 public:
  /// Builds the Box2D world: static map cells and the lattice border as static walls, one body
  /// per obstacle, the robot as a kinematic circle at the start cell's centre. The obstacle
  /// random stream is Rng(model.spec.seed, "obstacles"), independent of the planner.
  /// `model` must outlive the world (it is read, not copied: a map's model is megabytes).
  explicit PhysicsWorld(const Model& model);
  PhysicsWorld(Model&&) = delete;
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  /// Advances from step `step_index - 1` to `step_index`: applies the schedule for step_index,
  /// moves crawlers and kinematic movers, runs one Box2D step of dt_s. `robot_target_m` is where
  /// the robot must be at the end of this step (the sim moves it kinematically).
  void step(long step_index, const Vec2& robot_target_m);

  int body_count() const;
  /// Obstacle i's state; the reference stays valid, and follows every step, for the world's lifetime.
  const BodyState& body(int i) const;
  /// The world-space outline of obstacle i (empty when not present).
  void outline(int i, BodyOutline& out) const;
  /// Lattice cell indices obstacle i overlaps now (exact, positive area), appended to out.
  void cells(int i, std::vector<int>& out) const;
  /// The same cells as row spans, appended to out, piece after piece (pieces may share cells):
  /// cells() is span_cells() of them, so equal spans mean equal cells.
  void spans(int i, std::vector<CellSpan>& out) const;

  Vec2 robot_position() const;
  /// Indices of the obstacles whose bodies overlap the robot's disc now; -1 stands for the
  /// static map (walls and map cells).
  std::vector<int> robot_overlaps() const;
  /// The same test for the robot's disc centred at `centre_m` (e.g. where it stood before the
  /// step): which obstacles would overlap it there now.
  std::vector<int> overlaps_at(const Vec2& centre_m) const;

  /// Empty while every body's state is finite; once a step leaves a body with a non-finite
  /// position, angle or velocity (e.g. two dynamic bodies with friction 1e20 colliding), a
  /// message naming the body and the step. That body then has no outline and no cells.
  const std::string& fault() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dmiasim

// Stage 1 of drawing a frame (after MuJoCo's mjv_updateScene): Model + Snapshot -> an abstract
// list of shapes in pixel coordinates. No GL here; the backend only rasterises what this builds.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "model/model.h"
#include "render/scene/layout.h"
#include "image/raster.h"
#include "render/scene/types.h"
#include "sim/snapshot.h"

namespace dmiasim {

/// Draw order, back to front. Shapes are drawn sorted by layer, in insertion order within one.
enum class Layer : int {
  Background = 0,  ///< the clear colour (no shapes)
  Grid,            ///< lattice lines, under the cells (backends may cache background + grid)
  StaticCells,     ///< static map cells, then the true outlines of fixed bodies over them
  MovingCells,     ///< lattice cells occupied by moving bodies (seen, then unseen)
  DangerArea,
  Endpoints,     ///< start and goal cells
  Trail,
  OldPath,
  Bodies,        ///< true outlines of non-fixed bodies
  NewPath,
  DangerPoints,
  Sensor,        ///< the sensor range around the robot (robot.sensor_range_m > 0)
  Robot,         ///< the robot (with an amber ring while it waits)
  Strip,         ///< the text strip's background
  Overlay,       ///< text and scale bar
};

enum class DrawKind {
  Polygon,   ///< filled convex polygon (points, any orientation)
  Polyline,  ///< stroked line through points, `width_px` wide, round joins
  Circle,    ///< filled disc at points[0] of radius_px
  Text,      ///< text with its line's top-left at points[0], text_px the nominal size (font.h);
             ///< drawn onto the read-back frame by draw_texts(), not by the GL backend
  Grid,      ///< lattice lines: grid_cols x grid_rows cells from points[0] (top-left) to points[1]
};

/// Where grid line k (0..cells) of a grid starting at origin_px with cells of cell_px lies: a
/// whole pixel, the last line pulled inside the last pixel `last_px`. Cells use the same edges.
float grid_edge_px(float origin_px, double cell_px, int k, float last_px);

struct Shape {
  DrawKind kind = DrawKind::Polygon;
  Layer layer = Layer::Background;
  Rgba colour;
  std::vector<Px> points;
  float width_px = 1.0f;   ///< Polyline
  bool closed = false;     ///< Polyline: joins the last point to the first
  float radius_px = 0.0f;  ///< Circle
  std::string text;        ///< Text
  float text_px = 13.0f;   ///< Text: nominal size in pixels (whole)
  int grid_cols = 0;       ///< Grid: cells across
  int grid_rows = 0;       ///< Grid: cells down
};

struct Scene {
  int width_px = 0;
  int height_px = 0;
  Rgba background;
  std::vector<Shape> shapes;  ///< sorted by layer (stable) once build_scene returns

  /// Number of shapes on `layer` (tests).
  int count(Layer layer) const;
};

/// The colours of a frame; one place so tests and the legend agree.
struct Palette {
  Rgba background{250, 250, 247, 255};
  Rgba grid{222, 222, 218, 255};
  Rgba static_cell{58, 60, 68, 255};
  Rgba moving_cell{255, 150, 40, 96};       ///< translucent: the cells under a moving body
  Rgba unseen_cell{120, 120, 130, 70};      ///< cells of obstacles outside the sensor range
  Rgba unknown_cell{150, 162, 160, 255};    ///< a map's unknown cells (map_server's -1), as rviz greys them
  Rgba footprint_band{0, 170, 210, 80};     ///< free cells the robot's centre may not enter (its radius)
  Rgba inflation_band{150, 90, 210, 60};    ///< nav2's inflation cost band, strongest next to the footprint
  Rgba static_outline{175, 185, 210, 255};  ///< a fixed body's true outline over its cells
  Rgba body_unseen{135, 135, 145, 255};     ///< outline of a body the robot cannot see
  Rgba sensor{0, 150, 150, 150};            ///< the sensor range circle
  Rgba waiting{240, 160, 0, 255};           ///< ring around a waiting robot
  /// A body's colour by its kind's name, over the kind's own (ObstacleKind::colour); empty: each
  /// kind's own colour.
  std::map<std::string, Rgba> body_kinds;
  std::uint8_t body_fill_alpha = 56;        ///< fill of a body outline, same hue as its stroke
  Rgba danger_area{230, 30, 30, 56};        ///< Definition 3's square, translucent
  Rgba danger_point{200, 0, 0, 255};
  Rgba old_path{150, 172, 222, 255};        ///< faded, dashed
  Rgba held_path{235, 120, 20, 255};        ///< the kept infeasible antibody: dashed, never driven
  Rgba path{20, 80, 220, 255};
  Rgba trail{110, 200, 200, 255};
  Rgba robot{0, 150, 150, 255};
  Rgba robot_edge{0, 70, 70, 255};
  Rgba start{40, 175, 60, 255};
  Rgba goal{215, 35, 35, 255};
  Rgba strip{236, 236, 232, 255};
  Rgba text{28, 28, 28, 255};
  Rgba alert{190, 20, 20, 255};             ///< "no path"
};

/// The robot is drawn at its true radius, but never smaller than this (a real robot on a big map
/// would otherwise be a speck).
inline constexpr float kMinRobotRadiusPx = 3.5f;

/// The start and goal are drawn as their cells, but never smaller than a square of this side
/// (on a real map a cell is a pixel or less, and the legend would name markers nobody can see).
inline constexpr float kMinEndpointPx = 8.0f;

/// Steps over which the latest event's danger area, danger points and old path fade on step
/// frames, to kFadeFloor of their alpha, where they stay until the next event.
inline constexpr int kFadeSteps = 30;
inline constexpr double kFadeFloor = 0.3;
/// The alpha factor `event_age_steps` after an event.
double fade_factor(long event_age_steps);

/// The colour of a body outline by its kind: the palette's entry for the kind's name, else the
/// kind's own colour (scenario/obstacle_kind.h).
Rgba body_colour(const Palette& pal, MotionKind kind);

/// Builds the shapes of one frame. The lattice is snap.lattice when set (its occupancy), else an
/// empty lattice of the model's size with model.static_blocked. Pure: same input, same scene.
Scene build_scene(const Model& model, const Snapshot& snap, FrameSize size,
                  const Palette& pal = Palette{});

/// The status line, spelled out: "step 16   time 1.60 s   danger signals 2   generations 26
/// planner dmia   R = 4" (R only for planners that have one; "replan 3.2 ms" only with
/// output.frame_wall_time). Items joined by three spaces.
std::string status_line(const Snapshot& snap);
std::vector<std::string> status_items(const Snapshot& snap);

/// The cost line: the latest plan's F, "plan F = w_d*distance + w_t*turns + w_c*clearance = 1*46 +
/// 1*7 + 1*6 = 59", or "no path (the latest plan found none)", or "no feasible path (...)" for an
/// infeasible best antibody; then the executed path's F so far, "executed F so far = 31" (what
/// summary.json's executed F ends at); then "robot waiting (5 steps)" while it waits.
std::string cost_line(const Snapshot& snap);
std::vector<std::string> cost_items(const Snapshot& snap);

/// "R = 4" for dmia, dmia-repair and ais (Definition 3's R: DMIA-PP's danger area, and AIS-PP's
/// cut range and via-cell reach, the same R), "R = 4 (widened to 8)" when the planner widened it;
/// "" for the planners without one (astar, dstar-lite).
std::string radius_label(const Snapshot& snap);

/// The boundary of a union of convex pieces (a concave body's decomposition, a crawler's
/// squares): every piece edge that another piece does not share, chained into closed loops.
std::vector<std::vector<Vec2>> outline_loops(const std::vector<std::vector<Vec2>>& pieces);

/// Draws every Text shape of `scene` onto `img` (after the backend's read()).
void draw_texts(const Scene& scene, image::Raster& img);

/// A number as the status line prints it: an integer when it is one, else one decimal.
std::string format_number(double v);

}  // namespace dmiasim

// Stage 1 of drawing a frame (after MuJoCo's mjv_updateScene): Model + Snapshot -> an abstract
// list of shapes in pixel coordinates. No GL here; the backend only rasterises what this builds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "model/model.h"
#include "render/scene/layout.h"
#include "render/scene/types.h"
#include "sim/snapshot.h"

namespace dmiasim {

/// Draw order, back to front. Shapes are drawn sorted by layer, in insertion order within one.
enum class Layer : int {
  Background = 0,  ///< the clear colour (no shapes)
  Grid,            ///< lattice lines, under the cells (backends may cache background + grid)
  StaticCells,
  MovingCells,     ///< lattice cells occupied by moving bodies
  DangerArea,
  Endpoints,     ///< start and goal cells
  Trail,
  OldPath,
  Bodies,        ///< true outlines of non-fixed bodies
  NewPath,
  DangerPoints,
  Robot,
  Strip,         ///< the text strip's background
  Overlay,       ///< text and scale bar
};

enum class DrawKind {
  Polygon,   ///< filled convex polygon (points, any orientation)
  Polyline,  ///< stroked line through points, `width_px` wide, round joins
  Circle,    ///< filled disc at points[0] of radius_px
  Text,      ///< text at points[0] (top-left), glyph pixels of size text_px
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
  float text_px = 1.0f;    ///< Text: size of one font pixel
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
  Rgba body_static{110, 110, 110, 255};     ///< a scheduled (non-fixed) static body
  Rgba body_moving{230, 100, 0, 255};       ///< Velocity and Waypoints
  Rgba body_dynamic{150, 50, 200, 255};
  Rgba body_crawler{140, 85, 30, 255};
  std::uint8_t body_fill_alpha = 56;        ///< fill of a body outline, same hue as its stroke
  Rgba danger_area{230, 30, 30, 56};        ///< Definition 3's square, translucent
  Rgba danger_point{200, 0, 0, 255};
  Rgba old_path{150, 172, 222, 255};        ///< faded, dashed
  Rgba path{20, 80, 220, 255};
  Rgba trail{110, 200, 200, 255};
  Rgba robot{0, 150, 150, 255};
  Rgba robot_edge{0, 70, 70, 255};
  Rgba start{40, 175, 60, 255};
  Rgba goal{215, 35, 35, 255};
  Rgba strip{236, 236, 232, 255};
  Rgba text{28, 28, 28, 255};
};

/// The colour of a body outline by motion kind.
Rgba body_colour(const Palette& pal, MotionKind kind);

/// Builds the shapes of one frame. The lattice is snap.lattice when set (its occupancy), else an
/// empty lattice of the model's size with model.static_blocked. Pure: same input, same scene.
Scene build_scene(const Model& model, const Snapshot& snap, FrameSize size,
                  const Palette& pal = Palette{});

/// The status line, e.g. "step 16  t=1.60s  c=3  g=26  F=59 (d=46 t=7 b=6)  R=4  dmia  3.2 ms".
std::string status_line(const Snapshot& snap);

/// The status line in two halves, "step .. g=26" and "F=59 ... 3.2 ms", for narrow frames.
struct StatusParts {
  std::string head, tail;
};
StatusParts status_parts(const Snapshot& snap);

/// A number as the status line prints it: an integer when it is one, else one decimal.
std::string format_number(double v);

}  // namespace dmiasim

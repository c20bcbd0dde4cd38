// Scene -> triangles, the only geometry the backend draws: polygons as fans, lines as mitred
// strips, circles as fans. Text makes no triangles: it is antialiased coverage from the font,
// blended onto the frame after readback (draw_texts in scene.h).
//
// With `feather`, lines and circles get a 1 px fringe whose alpha falls to 0 (analytic
// antialiasing: smooth edges from a single-sample framebuffer). Cell rectangles and text sit on
// whole pixels and need none.
#pragma once

#include <cstdint>
#include <vector>

#include "render/scene/scene.h"

namespace dmiasim {

/// One triangle corner: position in image pixels (y down) and colour. 12 bytes, tightly packed.
struct Vertex {
  float x = 0.0f;
  float y = 0.0f;
  Rgba colour;
};
static_assert(sizeof(Vertex) == 12);

struct TessellateOptions {
  bool feather = false;  ///< 1 px alpha fringes on lines and circles
};

/// Fan segments for a circle of this radius: chords of about 2 px, between 12 and 128.
int circle_segments(float radius_px);

/// Turns sharper than this (mitre longer than kMiterLimit half-widths) get a round join instead.
inline constexpr float kMiterLimit = 2.0f;

/// Appends every shape of `scene` in order as triangles (3 vertices each) to `out`.
void tessellate(const Scene& scene, std::vector<Vertex>& out, TessellateOptions opt = {});
/// Appends one shape.
void tessellate(const Shape& shape, std::vector<Vertex>& out, TessellateOptions opt = {});

}  // namespace dmiasim

// Scene -> triangles, the only geometry the backend draws: polygons as fans, lines as quads with
// round joins, circles as fans, text as one quad per horizontal run of glyph pixels.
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

/// Fan segments for a circle of this radius: chords of about 2 px, between 12 and 128.
int circle_segments(float radius_px);

/// Appends every shape of `scene` in order as triangles (3 vertices each) to `out`.
void tessellate(const Scene& scene, std::vector<Vertex>& out);
/// Appends one shape.
void tessellate(const Shape& shape, std::vector<Vertex>& out);

}  // namespace dmiasim

// Polygon checks and convex decomposition, so that nothing reaches Box2D that would make
// b2PolygonShape::Set abort (more than 8 vertices, degenerate or collinear hulls).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/cell.h"

namespace dmiasim {

/// Signed area (positive when counter-clockwise), m^2.
double signed_area(std::span<const Vec2> poly);

/// Why `poly` is not a usable simple polygon, or nullopt when it is: fewer than 3 vertices,
/// non-finite coordinates, repeated consecutive vertices, an edge shorter than min_edge_m,
/// zero area, self-intersection (naming the two edges), too many vertices (> max_vertices).
std::optional<std::string> polygon_problem(std::span<const Vec2> poly, double min_edge_m = 0.01,
                                           int max_vertices = 1024);

/// Splits a simple polygon (either orientation) into convex counter-clockwise pieces of at most
/// max_vertices vertices each, every one safe for b2PolygonShape::Set. Precondition:
/// !polygon_problem(poly).
std::vector<std::vector<Vec2>> convex_decompose(std::span<const Vec2> poly, int max_vertices = 8);

}  // namespace dmiasim

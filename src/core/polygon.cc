// Polygon validation and convex decomposition (ear clipping + Hertel-Mehlhorn merging).
#include "core/polygon.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

namespace dmiasim {
namespace {

// Box2D welds vertices closer than 0.5 * b2_linearSlop (0.0025 m) and asserts on an area below
// FLT_EPSILON; these floors keep every piece well clear of both.
constexpr double kMinPieceArea_m2 = 1e-6;
constexpr double kMinPieceVertexGap_m = 0.005;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
double orient(const Vec2& a, const Vec2& b, const Vec2& c) { return cross(b - a, c - a); }

// How far b lies off the line a-c, m (0 when a == c).
double off_line_m(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double base_m = (c - a).norm();
  if (base_m == 0.0) return (b - a).norm();
  return std::abs(orient(a, b, c)) / base_m;
}

// A vertex this close to the line through its neighbours counts as collinear: a float ulp or so
// at the coordinate's magnitude (Box2D works in float), and never less than a micrometre.
double collinear_tol_m(const Vec2& p) { return 1e-6 + 4e-7 * std::max(std::abs(p.x()), std::abs(p.y())); }

bool on_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= p.y() &&
         p.y() <= std::max(a.y(), b.y());
}

// Closed segments a-b and c-d share at least one point.
bool segments_touch(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b);
  const double d3 = orient(a, b, c), d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  if (d1 == 0 && on_segment(a, c, d)) return true;
  if (d2 == 0 && on_segment(b, c, d)) return true;
  if (d3 == 0 && on_segment(c, a, b)) return true;
  if (d4 == 0 && on_segment(d, a, b)) return true;
  return false;
}

std::string fmt_m(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Drops vertices lying on the line through their neighbours; returns a CCW copy.
std::vector<Vec2> ccw_without_collinear(std::span<const Vec2> poly) {
  std::vector<Vec2> v(poly.begin(), poly.end());
  if (signed_area(v) < 0) std::reverse(v.begin(), v.end());
  bool changed = true;
  while (changed && v.size() > 3) {
    changed = false;
    for (std::size_t i = 0; i < v.size() && v.size() > 3; ++i) {
      const std::size_t n = v.size();
      const Vec2& a = v[(i + n - 1) % n];
      const Vec2& c = v[(i + 1) % n];
      // Only forward-collinear vertices: a spike that doubles back is not a simple polygon.
      if (off_line_m(a, v[i], c) <= collinear_tol_m(v[i]) && (v[i] - a).dot(c - v[i]) > 0) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        --i;
      }
    }
  }
  return v;
}

// Removes near-collinear and near-duplicate vertices from a convex CCW piece; returns false when
// what is left is not a usable Box2D polygon (the piece's area is then negligible).
bool make_box2d_safe(std::vector<Vec2>& piece) {
  bool changed = true;
  while (changed && piece.size() >= 3) {
    changed = false;
    const std::size_t n = piece.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = piece[(i + n - 1) % n];
      const Vec2& c = piece[(i + 1) % n];
      const bool too_close = (piece[i] - c).norm() < kMinPieceVertexGap_m;
      const bool flat = orient(a, piece[i], c) <= 0 || off_line_m(a, piece[i], c) <= collinear_tol_m(piece[i]);
      if (too_close || flat) {
        piece.erase(piece.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  if (piece.size() < 3) return false;
  for (std::size_t i = 0; i < piece.size(); ++i)
    for (std::size_t j = i + 1; j < piece.size(); ++j)
      if ((piece[i] - piece[j]).norm() < kMinPieceVertexGap_m) return false;
  return signed_area(piece) >= kMinPieceArea_m2;
}

// Triangle shape quality in (0, 1]: 1 for equilateral, near 0 for slivers.
double triangle_quality(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double twice_area = orient(a, b, c);
  const double sum_sq = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  if (sum_sq <= 0) return 0;
  return 2.0 * std::sqrt(3.0) * twice_area / sum_sq;
}

bool point_in_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  // Closed triangle: a point on an edge blocks the ear as well.
  return orient(a, b, p) >= 0 && orient(b, c, p) >= 0 && orient(c, a, p) >= 0;
}

// Ear clipping that always cuts the best-shaped ear, so slivers appear only when forced.
std::vector<std::vector<int>> triangulate(const std::vector<Vec2>& v) {
  const int n = static_cast<int>(v.size());
  std::vector<int> prev(n), next(n);
  for (int i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  std::vector<char> alive(n, 1);
  std::vector<double> quality(n, -1.0);  // < 0: not an ear
  auto evaluate = [&](int i) {
    const Vec2& a = v[prev[i]];
    const Vec2& b = v[i];
    const Vec2& c = v[next[i]];
    quality[i] = -1.0;
    if (orient(a, b, c) <= 0) return;
    // Only reflex (or flat) vertices can lie inside an ear candidate (Meisters' two-ears lemma).
    for (int j = next[next[i]]; j != prev[i]; j = next[j]) {
      if (orient(v[prev[j]], v[j], v[next[j]]) > 0) continue;
      if (point_in_triangle(v[j], a, b, c)) return;
    }
    quality[i] = triangle_quality(a, b, c);
  };
  for (int i = 0; i < n; ++i) evaluate(i);

  std::vector<std::vector<int>> tris;
  int remaining = n;
  int any = 0;
  while (remaining > 3) {
    int best = -1;
    for (int i = 0; i < n; ++i)
      if (alive[i] && quality[i] >= 0 && (best < 0 || quality[i] > quality[best])) best = i;
    bool emit = true;
    if (best < 0) {
      // Round-off left no ear: drop the flattest vertex without emitting a triangle.
      emit = false;
      double flattest = 0;
      for (int i = 0; i < n; ++i) {
        if (!alive[i]) continue;
        const double f = std::abs(orient(v[prev[i]], v[i], v[next[i]]));
        if (best < 0 || f < flattest) {
          best = i;
          flattest = f;
        }
      }
    }
    if (emit) tris.push_back({prev[best], best, next[best]});
    alive[best] = 0;
    next[prev[best]] = next[best];
    prev[next[best]] = prev[best];
    any = next[best];
    --remaining;
    evaluate(prev[best]);
    evaluate(next[best]);
  }
  if (orient(v[prev[any]], v[any], v[next[any]]) > 0) tris.push_back({prev[any], any, next[any]});
  return tris;
}

}  // namespace

double signed_area(std::span<const Vec2> poly) {
  const std::size_t n = poly.size();
  if (n < 3) return 0.0;
  double twice = 0.0;
  // Relative to the first vertex, to keep the sums small for polygons far from the origin.
  for (std::size_t i = 1; i + 1 < n; ++i) twice += cross(poly[i] - poly[0], poly[i + 1] - poly[0]);
  return 0.5 * twice;
}

std::optional<std::string> polygon_problem(std::span<const Vec2> poly, double min_edge_m, int max_vertices) {
  // Vertex and edge numbers in messages are 1-based; edge i joins vertex i and vertex i+1.
  const int n = static_cast<int>(poly.size());
  if (n < 3) return "has " + std::to_string(n) + " vertices; a polygon needs at least 3";
  if (n > max_vertices) return "has " + std::to_string(n) + " vertices; at most " + std::to_string(max_vertices);
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(poly[i].x()) || !std::isfinite(poly[i].y()))
      return "vertex " + std::to_string(i + 1) + " is not finite";
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    if (poly[i] == poly[j]) return "vertices " + std::to_string(i + 1) + " and " + std::to_string(j + 1) + " coincide";
  }
  for (int i = 0; i < n; ++i) {
    const double len_m = (poly[(i + 1) % n] - poly[i]).norm();
    if (len_m < min_edge_m)
      return "edge " + std::to_string(i + 1) + " is " + fmt_m(len_m) + " m long; edges must be at least " +
             fmt_m(min_edge_m) + " m";
  }
  // All vertices on one line: say so before the edges' overlap would be reported as a crossing.
  int far = 0;
  for (int i = 1; i < n; ++i)
    if ((poly[i] - poly[0]).squaredNorm() > (poly[far] - poly[0]).squaredNorm()) far = i;
  bool all_on_line = true;
  for (int i = 1; i < n && all_on_line; ++i)
    all_on_line = off_line_m(poly[0], poly[i], poly[far]) <= collinear_tol_m(poly[i]);
  if (all_on_line) return std::string("has zero area");
  const std::string simple = "; the polygon must be simple (not self-intersecting)";
  for (int i = 0; i < n; ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % n];
    // Neighbouring edges share a vertex; they only overlap when the second one doubles back.
    const Vec2& c = poly[(i + 2) % n];
    if (orient(a, b, c) == 0 && (b - a).dot(c - b) < 0)
      return "edges " + std::to_string(i + 1) + " and " + std::to_string((i + 1) % n + 1) + " cross" + simple;
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // edge n and edge 1 are neighbours
      if (segments_touch(a, b, poly[j], poly[(j + 1) % n]))
        return "edges " + std::to_string(i + 1) + " and " + std::to_string(j + 1) + " cross" + simple;
    }
  }
  if (std::abs(signed_area(poly)) < kMinPieceArea_m2) return std::string("has zero area");
  // A vertex nearly touching a non-neighbouring edge would make sliver pieces Box2D rejects.
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int k = (j + 1) % n;
      if (j == i || k == i) continue;
      const Vec2 e = poly[k] - poly[j];
      const double t = std::clamp((poly[i] - poly[j]).dot(e) / e.squaredNorm(), 0.0, 1.0);
      const double gap_m = (poly[j] + t * e - poly[i]).norm();
      if (gap_m < min_edge_m)
        return "vertex " + std::to_string(i + 1) + " is " + fmt_m(gap_m) + " m from edge " + std::to_string(j + 1) +
               "; keep vertices at least " + fmt_m(min_edge_m) + " m from edges they are not on";
    }
  }
  return std::nullopt;
}

std::vector<std::vector<Vec2>> convex_decompose(std::span<const Vec2> poly, int max_vertices) {
  assert(max_vertices >= 3);
  const std::vector<Vec2> v = ccw_without_collinear(poly);
  const int n = static_cast<int>(v.size());

  std::vector<std::vector<int>> pieces;
  if (n <= max_vertices && [&] {
        for (int i = 0; i < n; ++i)
          if (orient(v[(i + n - 1) % n], v[i], v[(i + 1) % n]) <= 0) return false;
        return true;
      }()) {
    pieces.emplace_back();
    for (int i = 0; i < n; ++i) pieces.back().push_back(i);
  } else {
    pieces = triangulate(v);
    // Hertel-Mehlhorn: drop a diagonal when the union of its two pieces stays strictly convex
    // and within the vertex cap. Directed edge (a, b) -> the piece that has it.
    std::map<std::pair<int, int>, int> owner;
    for (int p = 0; p < static_cast<int>(pieces.size()); ++p)
      for (std::size_t k = 0; k < pieces[p].size(); ++k)
        owner[{pieces[p][k], pieces[p][(k + 1) % pieces[p].size()]}] = p;
    std::vector<std::pair<int, int>> diagonals;
    for (const auto& [edge, p] : owner)
      if (edge.first < edge.second && owner.count({edge.second, edge.first})) diagonals.push_back(edge);
    // Longest diagonals first: removing them tends to leave rounder pieces.
    std::sort(diagonals.begin(), diagonals.end(), [&](auto a, auto b) {
      return (v[a.first] - v[a.second]).squaredNorm() > (v[b.first] - v[b.second]).squaredNorm();
    });
    auto convex_at = [&](int a, int b, int c) {
      return orient(v[a], v[b], v[c]) > 0 && off_line_m(v[a], v[b], v[c]) > collinear_tol_m(v[b]);
    };
    for (auto [u, w] : diagonals) {
      auto pu = owner.find({u, w});
      auto pw = owner.find({w, u});
      if (pu == owner.end() || pw == owner.end()) continue;
      const int p = pu->second, q = pw->second;
      if (p == q) continue;
      const auto& P = pieces[p];
      const auto& Q = pieces[q];
      if (static_cast<int>(P.size() + Q.size()) - 2 > max_vertices) continue;
      // P runs ... u, w ...; Q runs ... w, u .... Merged: P from w round to u, then Q strictly
      // between u and w.
      const auto ip = std::find(P.begin(), P.end(), w) - P.begin();
      const auto iq = std::find(Q.begin(), Q.end(), u) - Q.begin();
      std::vector<int> merged;
      for (std::size_t k = 0; k < P.size(); ++k) merged.push_back(P[(ip + k) % P.size()]);
      for (std::size_t k = 1; k + 1 < Q.size(); ++k) merged.push_back(Q[(iq + k) % Q.size()]);
      const std::size_t m = merged.size();
      // Only the corners at u and w changed.
      const std::size_t iu = P.size() - 1;  // u is the last of P's run
      if (!convex_at(merged[iu - 1], merged[iu], merged[(iu + 1) % m])) continue;
      if (!convex_at(merged[m - 1], merged[0], merged[1])) continue;
      for (std::size_t k = 0; k < P.size(); ++k) owner.erase({P[k], P[(k + 1) % P.size()]});
      for (std::size_t k = 0; k < Q.size(); ++k) owner.erase({Q[k], Q[(k + 1) % Q.size()]});
      pieces[p] = std::move(merged);
      pieces[q].clear();
      for (std::size_t k = 0; k < m; ++k) owner[{pieces[p][k], pieces[p][(k + 1) % m]}] = p;
    }
  }

  std::vector<std::vector<Vec2>> out;
  for (const auto& idx : pieces) {
    if (idx.empty()) continue;
    std::vector<Vec2> piece;
    for (int i : idx) piece.push_back(v[i]);
    if (make_box2d_safe(piece)) out.push_back(std::move(piece));
  }
  return out;
}

}  // namespace dmiasim

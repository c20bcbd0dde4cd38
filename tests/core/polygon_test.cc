#include "core/polygon.h"

#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rng.h"

namespace dmiasim {
namespace {

std::vector<Vec2> star(Rng& rng, int n, double r_min_m, double r_max_m, const Vec2& offset) {
  std::vector<Vec2> v;
  for (int i = 0; i < n; ++i) {
    // Jittered angles keep the vertex order while making the spacing irregular.
    const double a = 2 * std::numbers::pi * (i + 0.8 * rng.uniform()) / n;
    const double r = r_min_m + (r_max_m - r_min_m) * rng.uniform();
    v.push_back(offset + Vec2(r * std::cos(a), r * std::sin(a)));
  }
  return v;
}

// An x-monotone orthogonal polygon: column i spans [bottom_i, top_i] on a unit grid.
std::vector<Vec2> orthogonal(Rng& rng, int columns, double cell_m) {
  std::vector<int> bottom(columns), top(columns);
  for (int i = 0; i < columns; ++i) {
    do {
      bottom[i] = rng.uniform_int(0, 6);
      top[i] = rng.uniform_int(bottom[i] + 1, 10);
      // Neighbouring columns must share some height so the outline is one simple polygon.
    } while (i > 0 && (bottom[i] >= top[i - 1] || top[i] <= bottom[i - 1]));
  }
  std::vector<Vec2> v;
  auto add = [&](double x, double y) {
    const Vec2 p(x * cell_m, y * cell_m);
    if (v.empty() || v.back() != p) v.push_back(p);
  };
  for (int i = 0; i < columns; ++i) {
    add(i, bottom[i]);
    add(i + 1, bottom[i]);
  }
  for (int i = columns - 1; i >= 0; --i) {
    add(i + 1, top[i]);
    add(i, top[i]);
  }
  if (v.front() == v.back()) v.pop_back();
  return v;
}

void check_pieces(const std::vector<Vec2>& poly, const std::vector<std::vector<Vec2>>& pieces) {
  double sum_m2 = 0;
  for (const auto& piece : pieces) {
    ASSERT_GE(piece.size(), 3u);
    ASSERT_LE(piece.size(), 8u);
    const std::size_t n = piece.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 e1 = piece[(i + 1) % n] - piece[i];
      const Vec2 e2 = piece[(i + 2) % n] - piece[(i + 1) % n];
      EXPECT_GT(e1.x() * e2.y() - e1.y() * e2.x(), 0.0) << "piece not strictly convex and CCW";
    }
    const double a = signed_area(piece);
    EXPECT_GT(a, 0.0);
    sum_m2 += a;
    b2Vec2 pts[b2_maxPolygonVertices];
    for (std::size_t i = 0; i < n; ++i) pts[i].Set(static_cast<float>(piece[i].x()), static_cast<float>(piece[i].y()));
    b2PolygonShape shape;
    shape.Set(pts, static_cast<int32>(n));  // aborts the test binary on a bad piece
    EXPECT_EQ(shape.m_count, static_cast<int32>(n)) << "Box2D dropped a vertex";
  }
  const double area_m2 = std::abs(signed_area(poly));
  EXPECT_NEAR(sum_m2, area_m2, 1e-6 * area_m2 + 1e-6);
}

TEST(PolygonProblem, Messages) {
  using V = std::vector<Vec2>;
  EXPECT_EQ(polygon_problem(V{{0, 0}, {1, 0}}).value(), "has 2 vertices; a polygon needs at least 3");
  EXPECT_EQ(polygon_problem(V{{0, 0}, {1, 1}, {1, 0}, {0, 1}}).value(),
            "edges 1 and 3 cross; the polygon must be simple (not self-intersecting)");
  EXPECT_EQ(polygon_problem(V{{0, 0}, {1, 0}, {1, 0}, {0, 1}}).value(), "vertices 2 and 3 coincide");
  EXPECT_EQ(polygon_problem(V{{0, 0}, {1, 0}, {2, 0}}).value(), "has zero area");
  EXPECT_EQ(polygon_problem(V{{0, 0}, {1, 0}, {1, 1}, {1.001, 1}, {0, 1}}).value(),
            "edge 3 is 0.001 m long; edges must be at least 0.01 m");
  EXPECT_EQ(polygon_problem(V{{0, 0}, {1, 0}, {1, 1}, {0.5, 2}, {0, NAN}}).value(), "vertex 5 is not finite");
  V many(1500);
  for (int i = 0; i < 1500; ++i)
    many[i] = {std::cos(i * 2 * std::numbers::pi / 1500), std::sin(i * 2 * std::numbers::pi / 1500)};
  EXPECT_EQ(polygon_problem(many).value(), "has 1500 vertices; at most 1024");
  // A spike doubling back along its own edge.
  EXPECT_EQ(polygon_problem(V{{0, 0}, {2, 0}, {1, 0}, {1, 1}}).value(),
            "edges 1 and 2 cross; the polygon must be simple (not self-intersecting)");
  // Touching at a vertex is not simple either.
  EXPECT_TRUE(polygon_problem(V{{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 1}}).has_value());
  // A near-touch makes sliver pieces.
  EXPECT_EQ(polygon_problem(V{{0, 0}, {2, 0}, {2, 2}, {1, 0.002}, {0, 2}}).value(),
            "vertex 4 is 0.002 m from edge 1; keep vertices at least 0.01 m from edges they are not on");
  // Collinear neighbours and clockwise order are fine.
  EXPECT_FALSE(polygon_problem(V{{0, 0}, {0, 1}, {1, 1}, {2, 1}, {2, 0}}).has_value());
}

TEST(ConvexDecompose, ConvexPolygonIsOnePiece) {
  std::vector<Vec2> sq{{0, 0}, {0, 1}, {0.5, 1}, {1, 1}, {1, 0}};  // clockwise with a collinear vertex
  const auto pieces = convex_decompose(sq);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].size(), 4u);
  check_pieces(sq, pieces);
}

TEST(ConvexDecompose, LShape) {
  std::vector<Vec2> l{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  const auto pieces = convex_decompose(l);
  EXPECT_EQ(pieces.size(), 2u);
  check_pieces(l, pieces);
}

TEST(ConvexDecompose, RegularPolygonWithManyVerticesSplitsUnderTheCap) {
  std::vector<Vec2> v;
  for (int i = 0; i < 40; ++i)
    v.push_back({3 * std::cos(i * 2 * std::numbers::pi / 40), 3 * std::sin(i * 2 * std::numbers::pi / 40)});
  ASSERT_FALSE(polygon_problem(v));
  const auto pieces = convex_decompose(v);
  check_pieces(v, pieces);
  EXPECT_LE(pieces.size(), 8u);  // 40 vertices need at least 7 pieces of <= 8
}

TEST(ConvexDecompose, RandomStarPolygons) {
  Rng rng(11, "star");
  int tested = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = rng.uniform_int(3, 200);
    const Vec2 offset = trial % 3 == 0 ? Vec2(250.0, -120.0) : Vec2(0.0, 0.0);
    auto poly = star(rng, n, 0.5, 5.0, offset);
    if (polygon_problem(poly)) continue;
    if (trial % 2) std::reverse(poly.begin(), poly.end());
    SCOPED_TRACE("trial " + std::to_string(trial) + " n " + std::to_string(n));
    check_pieces(poly, convex_decompose(poly));
    ++tested;
  }
  EXPECT_GT(tested, 200);
}

TEST(ConvexDecompose, RandomOrthogonalPolygons) {
  Rng rng(12, "orthogonal");
  for (int trial = 0; trial < 300; ++trial) {
    auto poly = orthogonal(rng, rng.uniform_int(1, 60), trial % 2 ? 1.0 : 0.05);
    ASSERT_FALSE(polygon_problem(poly)) << *polygon_problem(poly);
    if (trial % 3 == 0) std::reverse(poly.begin(), poly.end());
    SCOPED_TRACE("trial " + std::to_string(trial));
    check_pieces(poly, convex_decompose(poly));
  }
}

TEST(ConvexDecompose, Comb) {
  // Twenty thin teeth: many reflex vertices, pieces must not exceed the cap.
  std::vector<Vec2> v{{0, 0}, {40, 0}, {40, 1}};
  for (int i = 19; i >= 0; --i) {
    v.push_back({2.0 * i + 1, 1});
    v.push_back({2.0 * i + 1, 5});
    v.push_back({2.0 * i, 5});
    v.push_back({2.0 * i, 1});
  }
  ASSERT_FALSE(polygon_problem(v)) << *polygon_problem(v);
  check_pieces(v, convex_decompose(v));
  for (int cap : {3, 4, 5}) {
    for (const auto& piece : convex_decompose(v, cap)) EXPECT_LE(static_cast<int>(piece.size()), cap);
  }
}

TEST(ConvexDecompose, Spiral) {
  // A strip 1 m wide wound twice round: far from star-shaped, every piece must stay inside it.
  std::vector<Vec2> outer, inner;
  for (int i = 0; i <= 200; ++i) {
    const double t = 4 * std::numbers::pi * i / 200;
    const double r = 1.5 + 0.5 * t;
    outer.push_back({(r + 0.5) * std::cos(t), (r + 0.5) * std::sin(t)});
    inner.push_back({(r - 0.5) * std::cos(t), (r - 0.5) * std::sin(t)});
  }
  std::vector<Vec2> v = outer;
  v.insert(v.end(), inner.rbegin(), inner.rend());
  ASSERT_FALSE(polygon_problem(v)) << *polygon_problem(v);
  check_pieces(v, convex_decompose(v));
}

TEST(ConvexDecompose, MaximumSizeStar) {
  Rng rng(13, "big");
  std::vector<Vec2> v;
  do {
    v = star(rng, 1024, 20.0, 40.0, Vec2(0, 0));
  } while (polygon_problem(v));
  const auto pieces = convex_decompose(v);
  check_pieces(v, pieces);
  EXPECT_LT(pieces.size(), 1024u);
}

TEST(ConvexDecompose, RandomVertexSoupAcceptedOnlyWhenSimple) {
  // Random vertex lists are mostly self-intersecting; whatever polygon_problem accepts must
  // decompose into pieces that tile it (a missed crossing would break the area sum).
  Rng rng(14, "soup");
  int accepted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int n = rng.uniform_int(3, 9);
    std::vector<Vec2> v;
    for (int i = 0; i < n; ++i) v.push_back({rng.uniform_int(0, 6) * 0.5, rng.uniform_int(0, 6) * 0.5});
    if (polygon_problem(v)) continue;
    ++accepted;
    SCOPED_TRACE("trial " + std::to_string(trial));
    check_pieces(v, convex_decompose(v));
  }
  EXPECT_GT(accepted, 200);
}

}  // namespace
}  // namespace dmiasim

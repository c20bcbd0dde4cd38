// 50 moving convex bodies (boxes and hexagons a few cells across, rotating) rasterised onto a
// 512x512 lattice once per simulation step.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/rng.h"
#include "lattice/lattice.h"
#include "lattice/rasterise.h"

namespace dmiasim {
namespace {

constexpr int kSide = 512;
constexpr int kBodies = 50;
constexpr double kCellM = 0.1;
constexpr double kDtS = 0.05;

struct Body {
  std::vector<Vec2> local_m;  // counter-clockwise, about the origin
  Vec2 pos_m, vel_mps;
  double angle_rad, omega_radps;
};

std::vector<Body> make_bodies() {
  Rng rng(1, "bench.rasterise");
  std::vector<Body> bodies;
  const double side_m = kSide * kCellM;
  for (int i = 0; i < kBodies; ++i) {
    Body b;
    const double r_m = kCellM * (1.5 + 3.0 * rng.uniform());  // 3..9 cells across
    if (i % 2 == 0) {
      const double hw = r_m, hh = r_m * (0.4 + 0.6 * rng.uniform());
      b.local_m = {{-hw, -hh}, {hw, -hh}, {hw, hh}, {-hw, hh}};
    } else {
      for (int k = 0; k < 6; ++k) {
        const double a = k * std::numbers::pi / 3.0;
        b.local_m.push_back({r_m * std::cos(a), r_m * std::sin(a)});
      }
    }
    b.pos_m = {side_m * rng.uniform(), side_m * rng.uniform()};
    b.vel_mps = {4.0 * rng.uniform() - 2.0, 4.0 * rng.uniform() - 2.0};
    b.angle_rad = 2 * std::numbers::pi * rng.uniform();
    b.omega_radps = 2.0 * rng.uniform() - 1.0;
    bodies.push_back(std::move(b));
  }
  return bodies;
}

void step(std::vector<Body>& bodies) {
  const double side_m = kSide * kCellM;
  for (Body& b : bodies) {
    b.pos_m += kDtS * b.vel_mps;
    b.angle_rad += kDtS * b.omega_radps;
    for (int k = 0; k < 2; ++k) {  // bounce off the walls
      if (b.pos_m[k] < 0 || b.pos_m[k] > side_m) b.vel_mps[k] = -b.vel_mps[k];
    }
  }
}

void world_vertices(const Body& b, std::vector<Vec2>& out) {
  const double c = std::cos(b.angle_rad), s = std::sin(b.angle_rad);
  out.clear();
  for (const Vec2& v : b.local_m) out.push_back({b.pos_m.x() + c * v.x() - s * v.y(), b.pos_m.y() + s * v.x() + c * v.y()});
}

// Move every body one step, then rasterise all of them.
void BM_Rasterise50Bodies512(benchmark::State& state) {
  std::vector<Body> bodies = make_bodies();
  std::vector<Vec2> verts;
  std::vector<int> cells;
  std::size_t covered = 0;
  for (auto _ : state) {
    step(bodies);
    cells.clear();
    for (const Body& b : bodies) {
      world_vertices(b, verts);
      rasterise_convex(verts, kSide, kSide, kCellM, cells);
    }
    covered = cells.size();
    benchmark::DoNotOptimize(cells.data());
  }
  state.counters["cells"] = static_cast<double>(covered);
}

// The same, plus moving the bodies' footprints on the lattice (remove the old cells, add the new).
void BM_Rasterise50Bodies512_UpdateLattice(benchmark::State& state) {
  std::vector<Body> bodies = make_bodies();
  Lattice lat(kSide, kSide, kCellM);
  std::vector<Vec2> verts;
  std::vector<int> cells, previous;
  for (auto _ : state) {
    step(bodies);
    cells.clear();
    for (const Body& b : bodies) {
      world_vertices(b, verts);
      rasterise_convex(verts, kSide, kSide, kCellM, cells);
    }
    for (int i : previous) lat.remove_dynamic(i);
    for (int i : cells) lat.add_dynamic(i);
    previous.swap(cells);
    benchmark::DoNotOptimize(lat.revision());
  }
}

BENCHMARK(BM_Rasterise50Bodies512)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Rasterise50Bodies512_UpdateLattice)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace dmiasim

BENCHMARK_MAIN();

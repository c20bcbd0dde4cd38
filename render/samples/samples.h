// Hand-made frames shared by the render tests, the golden image and the benchmark (as Box2D's
// tests and benchmarks share scene builders), so a benchmark frame can also be looked at.
#pragma once

#include <cstdint>
#include <memory>

#include "lattice/lattice.h"
#include "model/model.h"
#include "sim/snapshot.h"

namespace dmiasim::samples {

/// A model, the lattice the snapshot points at, and the snapshot. Movable (the lattice is on the
/// heap, so snap.lattice stays valid).
struct SampleFrame {
  Model model;
  std::unique_ptr<Lattice> lattice;
  Snapshot snap;
};

/// 4 x 3 cells of 1 m: static cell (0,0), a moving body on cell (2,2), path (1,0)->(1,1)->(2,1)
/// ->(3,1), start (1,0), goal (3,1), robot at the start, no danger.
SampleFrame tiny();

/// 16 x 12 cells of 0.5 m with every element of a frame: static walls, a fixed obstacle, one body
/// of each motion kind, an old and a new path, two danger points with R = 3, a trail.
SampleFrame handmade();

/// `width` x `height` cells with `obstacles` random boxes (half of them moving), a static border
/// wall, a staircase path across them and the old path beside it, danger points: the benchmark
/// frame. Any shape of at least 7 x 7 cells. Deterministic in `seed`.
SampleFrame cluttered(int width, int height, int obstacles, std::uint64_t seed);

}  // namespace dmiasim::samples

// Small maps shared by the clonal planner tests (and the same builder style as the benchmark).
#pragma once

#include <string>
#include <vector>

#include "core/rng.h"
#include "lattice/lattice.h"
#include "planner/astar/astar.h"

namespace dmiasim::testing_maps {

/// A lattice from ASCII rows, top row first: '#' blocked, anything else free.
inline Lattice from_rows(const std::vector<std::string>& rows) {
  const int h = static_cast<int>(rows.size()), w = static_cast<int>(rows[0].size());
  Lattice lat(w, h, 1.0);
  for (int r = 0; r < h; ++r) {
    for (int x = 0; x < w; ++x) {
      if (rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(x)] == '#') lat.set_static({x, h - 1 - r}, true);
    }
  }
  return lat;
}

/// w x h with about `fraction` of the cells blocked at random, the two corners kept free.
inline Lattice random_map(int w, int h, double fraction, std::uint64_t seed, Cell keep_a, Cell keep_b) {
  Lattice lat(w, h, 1.0);
  Rng rng(seed, "test.map");
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const Cell c{x, y};
      if (c == keep_a || c == keep_b) continue;
      if (rng.bernoulli(fraction)) lat.set_static(c, true);
    }
  }
  return lat;
}

/// Blocks a k x k square centred on `centre` (clipped), keeping `keep_a` and `keep_b` free.
inline void block_square(Lattice& lat, Cell centre, int k, Cell keep_a, Cell keep_b) {
  for (int dy = -(k / 2); dy <= k / 2; ++dy) {
    for (int dx = -(k / 2); dx <= k / 2; ++dx) {
      const Cell c{centre.x + dx, centre.y + dy};
      if (!lat.inside(c) || c == keep_a || c == keep_b) continue;
      lat.set_static(c, true);
    }
  }
}

}  // namespace dmiasim::testing_maps

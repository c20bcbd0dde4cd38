// What the tests that run nav2's real maps through the binary share: where the maps are, the
// robot's points from trajectory.csv, and a point's distance to the map's blocked cells.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scenario/rosmap.h"

namespace dmiasim::testing_ros_maps {

/// DMIASIM_ROS_MAPS_DIR, else ../shared/data/ros-maps next to the repository.
inline std::filesystem::path maps_dir() {
  const char* env = std::getenv("DMIASIM_ROS_MAPS_DIR");
  return env != nullptr ? std::filesystem::path(env)
                        : std::filesystem::path(DMIASIM_SOURCE_DIR) / ".." / "shared" / "data" / "ros-maps";
}

struct Point {
  double x_m = 0, y_m = 0;
};

/// The robot's positions, one per row of trajectory.csv (step,time_s,x_m,y_m,...).
inline std::vector<Point> read_points(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // the header
  std::vector<Point> out;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string step, t, x, y;
    std::getline(ss, step, ',');
    std::getline(ss, t, ',');
    std::getline(ss, x, ',');
    std::getline(ss, y, ',');
    out.push_back({std::stod(x), std::stod(y)});
  }
  return out;
}

/// The distance from p to the square of the nearest blocked cell (lattice metres; cell (x, y)
/// spans [x, x + 1] * cell_m), or cap_m when none lies within cap_m.
inline double distance_to_blocked_m(const GridMap& g, double cell_m, const Point& p, double cap_m) {
  double best = cap_m;
  const int reach = static_cast<int>(std::ceil(cap_m / cell_m)) + 1;
  const int cx = static_cast<int>(std::floor(p.x_m / cell_m)), cy = static_cast<int>(std::floor(p.y_m / cell_m));
  for (int y = std::max(0, cy - reach); y <= std::min(g.height - 1, cy + reach); ++y) {
    for (int x = std::max(0, cx - reach); x <= std::min(g.width - 1, cx + reach); ++x) {
      if (g.blocked[static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width) + static_cast<std::size_t>(x)] == 0)
        continue;
      const double dx = std::max({x * cell_m - p.x_m, 0.0, p.x_m - (x + 1) * cell_m});
      const double dy = std::max({y * cell_m - p.y_m, 0.0, p.y_m - (y + 1) * cell_m});
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return best;
}

}  // namespace dmiasim::testing_ros_maps

// nav2's depot and warehouse maps with a robot of nav2's size (radius 0.25 m), boxes and a
// crawler in the aisles (scenarios/examples/*-aisles.yaml), run by the real dmiasim binary. For
// every planner that reaches the goal: no collision with the map, and every point of
// trajectory.csv at least the radius from every blocked cell of the map as nav2 reads it.
// The maps are read from DMIASIM_ROS_MAPS_DIR, else ../shared/data/ros-maps next to the
// repository; each test skips, saying so, when they are absent.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ros_map_runs.h"
#include "scenario/rosmap.h"
#include "subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;

const fs::path kSource = DMIASIM_SOURCE_DIR;
constexpr double kRadiusM = 0.25;

using testing_ros_maps::maps_dir;
using testing_ros_maps::Point;
using testing_ros_maps::read_points;

// The smallest distance from any point to the square of any blocked cell, searched within a
// window of a metre (more than the radius: a larger distance passes whatever it is).
double min_clearance_m(const GridMap& g, double cell_m, const std::vector<Point>& pts) {
  double best = 1.0;
  for (const Point& p : pts) best = std::min(best, testing_ros_maps::distance_to_blocked_m(g, cell_m, p, 1.0));
  return best;
}

struct Case {
  const char* map;
  const char* planner;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.map << " " << c.planner; }

class RealMaps : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    if (!fs::exists(maps_dir() / (std::string(GetParam().map) + ".yaml"))) {
      GTEST_SKIP() << "nav2's " << GetParam().map << " map not found in " << maps_dir().string()
                   << " (set DMIASIM_ROS_MAPS_DIR to the folder holding depot.yaml and warehouse.yaml)";
    }
    dir_ = fs::temp_directory_path() / ("dmiasim_real_maps_" + std::to_string(::getpid()) + "_" + GetParam().map + "_" +
                                        GetParam().planner);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

TEST_P(RealMaps, EveryPlannerThatReachesKeepsTheRobotsRadiusFromTheMap) {
  const Case c = GetParam();
  const fs::path yaml = fs::absolute(maps_dir() / (std::string(c.map) + ".yaml"));
  const fs::path scenario = kSource / "scenarios" / "examples" / (std::string(c.map) + "-aisles.yaml");
  const fs::path out = dir_ / "out";
  std::vector<std::string> args = {"run", scenario.string(), "--planner", c.planner, "--set", "map.ros=" + yaml.string(),
                                   "--set", "robot.radius_m=0.25", "--frames", "none", "--out", out.string(), "-q"};
  const sp::Result r = sp::run(args, dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  // Every planner reaches the goal, the paper's clonal planners too (measured on 2026-12-23: dmia
  // 529 and 895 steps, ais 403 and 842, on depot and warehouse, about a second each).
  ASSERT_EQ(s["outcome"], "reached") << c.map << " " << c.planner;
  for (const auto& col : s["collisions"]["list"]) EXPECT_NE(col.value("obstacle", ""), "map") << "at step " << col["step"];
  EXPECT_EQ(s["collisions"]["robot"], 0);

  // The map as nav2 reads it, straight from its files; the lattice is its pixels.
  RosMapYaml info;
  const GridMap g = load_ros_map(yaml.string(), yaml.string(), &info);
  const std::vector<Point> pts = read_points(out / "trajectory.csv");
  ASSERT_GT(pts.size(), 100u);
  const double clearance_m = min_clearance_m(g, info.resolution_m, pts);
  EXPECT_GE(clearance_m, kRadiusM - 1e-9) << c.map << " " << c.planner;
  // The goal was reached: the last point is the goal's cell centre, far from the start.
  EXPECT_GT(std::hypot(pts.back().x_m - pts.front().x_m, pts.back().y_m - pts.front().y_m), 10.0);
}

INSTANTIATE_TEST_SUITE_P(
    Nav2, RealMaps,
    ::testing::Values(Case{"depot", "astar"}, Case{"depot", "dstar-lite"}, Case{"depot", "dmia-repair"},
                      Case{"depot", "dmia"}, Case{"depot", "ais"}, Case{"warehouse", "astar"},
                      Case{"warehouse", "dstar-lite"}, Case{"warehouse", "dmia-repair"},
                      Case{"warehouse", "dmia"}, Case{"warehouse", "ais"}),
    [](const ::testing::TestParamInfo<Case>& i) {
      std::string n = std::string(i.param.map) + "_" + i.param.planner;
      std::replace(n.begin(), n.end(), '-', '_');
      return n;
    });

// Without the footprint (the radius the lattice used to ignore) A* hugs the racks: the same run
// with a robot of a tenth of a millimetre's footprint but a 0.25 m body collides with the map.
TEST(RealMapsFootprint, APointFootprintHitsTheRacksWhereTheRealOneDoesNot) {
  const fs::path yaml = fs::absolute(maps_dir() / "warehouse.yaml");
  if (!fs::exists(yaml)) GTEST_SKIP() << "nav2's warehouse map not found in " << maps_dir().string();
  const fs::path dir = fs::temp_directory_path() / ("dmiasim_real_maps_point_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path scenario = kSource / "scenarios" / "examples" / "warehouse-aisles.yaml";
  // The clearance B of 8-adjacent cells is what keeps a point robot off the racks; with w_clearance
  // 0 and the footprint of a 0.01 m robot the path touches the rack outlines.
  const sp::Result r = sp::run({"run", scenario.string(), "--planner", "astar", "--set", "map.ros=" + yaml.string(),
                                "--set", "robot.radius_m=0.01", "--set", "cost.w_clearance=0", "--frames", "none",
                                "--out", (dir / "out").string(), "-q"},
                               dir);
  ASSERT_EQ(r.code, 0) << r.err;
  RosMapYaml info;
  const GridMap g = load_ros_map(yaml.string(), yaml.string(), &info);
  EXPECT_LT(min_clearance_m(g, info.resolution_m, read_points(dir / "out" / "trajectory.csv")), kRadiusM);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dmiasim

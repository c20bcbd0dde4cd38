// nav2's inflation band as a user turns it on: `robot.inflation_radius_m` on nav2's depot map
// (scenarios/examples/depot-aisles.yaml), run by the real dmiasim binary with each exact planner.
// With the band priced by the clearance term, the executed path keeps farther from the map's
// walls than the same run without it, and summary.json reports the band's share of B. The map is
// read from DMIASIM_ROS_MAPS_DIR, else ../shared/data/ros-maps next to the repository; the test
// skips, saying so, when it is absent.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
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
constexpr double kWindowM = 1.0;  // distances are measured up to this far (the band is 0.55 m)

using testing_ros_maps::maps_dir;
using testing_ros_maps::Point;
using testing_ros_maps::read_points;

// Per point, the distance from the point to the nearest blocked cell's square, capped at kWindowM.
std::vector<double> wall_distances_m(const GridMap& g, double cell_m, const std::vector<Point>& pts) {
  std::vector<double> out;
  for (const Point& p : pts) out.push_back(testing_ros_maps::distance_to_blocked_m(g, cell_m, p, kWindowM));
  return out;
}

class InflationBandRun : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    if (!fs::exists(maps_dir() / "depot.yaml")) {
      GTEST_SKIP() << "nav2's depot map not found in " << maps_dir().string()
                   << " (set DMIASIM_ROS_MAPS_DIR to the folder holding depot.yaml)";
    }
    dir_ = fs::temp_directory_path() / ("dmiasim_band_run_" + std::to_string(::getpid()) + "_" + GetParam());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  // Runs depot-aisles with `inflation_m` (0: no band); returns summary.json, the points in *pts.
  nlohmann::json run(double inflation_m, std::vector<Point>* pts) {
    const fs::path yaml = fs::absolute(maps_dir() / "depot.yaml");
    const fs::path scenario = kSource / "scenarios" / "examples" / "depot-aisles.yaml";
    const fs::path out = dir_ / ("out" + std::to_string(inflation_m));
    std::ostringstream inflation;
    inflation << "robot.inflation_radius_m=" << inflation_m;
    const sp::Result r = sp::run({"run", scenario.string(), "--planner", GetParam(), "--set", "map.ros=" + yaml.string(),
                                  "--set", inflation.str(), "--frames", "none", "--out", out.string(), "-q"},
                                 dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    std::ifstream in(out / "summary.json");
    *pts = read_points(out / "trajectory.csv");
    return nlohmann::json::parse(in);
  }
  fs::path dir_;
};

TEST_P(InflationBandRun, ThePricedBandKeepsThePathFartherFromTheWalls) {
  std::vector<Point> plain_pts, band_pts;
  const nlohmann::json plain = run(0.0, &plain_pts);
  const nlohmann::json band = run(0.55, &band_pts);  // nav2's default inflation radius
  ASSERT_EQ(plain["outcome"], "reached");
  ASSERT_EQ(band["outcome"], "reached");
  EXPECT_FALSE(plain["executed"].contains("clearance_band"));
  ASSERT_TRUE(band["executed"].contains("clearance_band"));
  EXPECT_GT(band["executed"]["clearance_band"].get<double>(), 0.0);

  const fs::path yaml = fs::absolute(maps_dir() / "depot.yaml");
  RosMapYaml info;
  const GridMap g = load_ros_map(yaml.string(), yaml.string(), &info);
  const std::vector<double> a = wall_distances_m(g, info.resolution_m, plain_pts);
  const std::vector<double> b = wall_distances_m(g, info.resolution_m, band_pts);
  ASSERT_GT(a.size(), 100u);
  ASSERT_GT(b.size(), 100u);
  auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    for (const double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  const double closest_plain = *std::min_element(a.begin(), a.end());
  const double closest_band = *std::min_element(b.begin(), b.end());
  // Measured on 2026-12-23: closest 0.275 m without the band and 0.460 m with it (A*), 0.325 and
  // 0.460 m (D* Lite); the mean distance within 1 m of the walls 0.74 against 0.88 m (A*), 0.81
  // against 0.88 m (D* Lite).
  EXPECT_GT(closest_band, closest_plain + 0.1) << GetParam();
  EXPECT_GT(mean(b), mean(a) + 0.03) << GetParam();
  // With the band no executed cell is next to an obstacle.
  EXPECT_EQ(band["executed"]["clearance"].get<int>(), 0);
  std::cout << GetParam() << ": closest " << closest_plain << " m without the band, " << closest_band
            << " m with it; mean within " << kWindowM << " m " << mean(a) << " against " << mean(b) << "\n";
}

INSTANTIATE_TEST_SUITE_P(ExactPlanners, InflationBandRun, ::testing::Values("astar", "dstar-lite"),
                         [](const auto& p) { return std::string(p.param) == "astar" ? "astar" : "dstar_lite"; });

}  // namespace
}  // namespace dmiasim

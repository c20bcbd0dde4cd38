// The documented limits, and robustness: mangled scenarios fail with an InputError, never with
// another exception or a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/rng.h"
#include "planner/factory.h"
#include "scenario/loader.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

const char* const kMinimal = "lattice: {width: 8, height: 8}\nrobot: {start: [0, 0], goal: [7, 7]}\n";

std::string error_of(std::string_view yaml) {
  try {
    load_scenario_text(yaml, "t.yaml", "");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(loaded)";
}

std::string obstacles(int n) {
  std::string s = std::string(kMinimal) + "obstacles:\n";
  for (int i = 0; i < n; ++i) s += "  - {id: o" + std::to_string(i) + ", shape: {circle: 0.5}}\n";
  return s;
}

TEST(ScenarioLimits, ObstacleCount) {
  EXPECT_EQ(error_of(obstacles(10'000)), "(loaded)");
  EXPECT_EQ(error_of(obstacles(10'001)), "t.yaml:4:3: obstacles: has 10001 entries; allowed: 0 to 10000 obstacles");
}

TEST(ScenarioLimits, LatticeCells) {
  EXPECT_EQ(error_of("lattice: {width: 4096, height: 4096}\nrobot: {start: [0, 0], goal: [7, 7]}\n"), "(loaded)");
  EXPECT_EQ(error_of("lattice: {width: 4097, height: 4096}\nrobot: {start: [0, 0], goal: [7, 7]}\n"),
            "t.yaml:1:10: lattice: 4097 x 4096 cells is too large; allowed: at most 16777216 cells (e.g. 4096 x 4096)");
  EXPECT_EQ(error_of("lattice: {width: 16777217, height: 1}\nrobot: {start: [0, 0], goal: [7, 0]}\n"),
            "t.yaml:1:18: lattice.width: got 16777217; allowed: an integer in [1, 16777216]");
}

TEST(ScenarioLimits, PolygonVertices) {
  auto polygon = [](int n) {
    // A convex n-gon of radius 3 m: valid for any n >= 3.
    std::string s = std::string(kMinimal) + "obstacles:\n  - id: p\n    shape:\n      polygon: [";
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * 3.14159265358979 * i / n;
      s += (i ? ", [" : "[") + std::to_string(3.0 * std::cos(a)) + ", " + std::to_string(3.0 * std::sin(a)) + "]";
    }
    return s + "]\n";
  };
  EXPECT_EQ(error_of(polygon(1024)), "(loaded)");
  EXPECT_EQ(error_of(polygon(1025)), "t.yaml:6:16: obstacles[0].shape.polygon: has 1025 entries; allowed: 3 to 1024 vertices");
}

TEST(ScenarioLimits, Steps) {
  EXPECT_EQ(error_of(std::string(kMinimal) + "max_steps: 10000000\n"), "(loaded)");
  EXPECT_EQ(error_of(std::string(kMinimal) + "max_steps: 10000001\n"),
            "t.yaml:3:12: max_steps: got 10000001; allowed: an integer in [1, 10000000]");
}

TEST(ScenarioLimits, ScenarioBytes) {
  std::string big = std::string(kMinimal) + "description: \"";
  big.append((16u << 20) - big.size() + 1, 'x');
  EXPECT_EQ(error_of(big), "t.yaml: scenario is 16777217 bytes; allowed: at most 16 MiB (16777216 bytes)");
}

TEST(ScenarioLimits, MapFileBytes) {
  const fs::path dir = fs::temp_directory_path() / "dmiasim_limits_test";
  fs::create_directories(dir);
  const fs::path map = dir / "huge.map";
  { std::ofstream(map) << "type octile\n"; }
  fs::resize_file(map, (64u << 20) + 1);  // sparse: costs no disk
  EXPECT_EQ(error_of("map: {file: " + map.string() + "}\nrobot: {start: [0, 0], goal: [1, 1]}\n"),
            "t.yaml:1:13: map.file: map file is 67108865 bytes; allowed: at most 64 MiB (67108864 bytes)");
  fs::remove_all(dir);
}

const char* const kRich = R"(name: rich
seed: 5
lattice: {width: 10, height: 6, cell_m: 0.5}
map:
  rows: ["..........", "..##......", "..........", "....@@....", "..........", ".........."]
obstacles:
  - {id: poly, shape: {polygon: [[0, 0], [2, 0], [2, 1], [1, 2], [0, 1]]}, pose: {position_m: [2, 2], angle_deg: 10}}
  - {id: v, type: velocity, shape: {circle: 0.4}, velocity_mps: [1, -1], schedule: [{at_s: 0.5, action: jump, pose: {position_m: [1, 1]}}]}
  - {id: w, type: crawler, crawler: {cells: [[7, 1], [7, 2], [8, 2]], move_probability: 0.3}}
  - {id: p, type: waypoints, shape: {box: [1, 0.5]}, waypoints: {points_m: [[1, 1], [4, 1]], mode: once}}
robot: {start: [0, 0], goal: [9, 5], radius_m: 0.2}
planner: {algorithm: dmia, dmia: {danger_radius: 3, clonal_rate: 0.5}}
expect: {outcome: reached, f_max: 30}
)";

// Deleting, duplicating or replacing single bytes of a valid file gives either a valid spec or
// an InputError: never another exception type.
TEST(ScenarioRobustness, MangledFilesFailCleanly) {
  ASSERT_EQ(error_of(kRich), "(loaded)");
  Rng rng(2024, "tests.scenario.mangle");
  const std::string base = kRich;
  const char alphabet[] = "[]{}:,-#&*!|>'\"\t\n 0.9xe\xff";
  int loaded = 0, rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = base;
    const int edits = rng.uniform_int(1, 3);
    for (int e = 0; e < edits; ++e) {
      const auto at = static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(text.size()) - 1));
      switch (rng.uniform_int(0, 2)) {
        case 0: text.erase(at, 1); break;
        case 1: text.insert(at, 1, text[at]); break;
        default: text[at] = alphabet[rng.uniform_int(0, static_cast<int>(sizeof alphabet) - 2)]; break;
      }
    }
    try {
      load_scenario_text(text, "m.yaml", "");
      ++loaded;
    } catch (const InputError& err) {
      ++rejected;
      EXPECT_EQ(std::string(err.what()).find('\n'), std::string::npos) << err.what();
    } catch (const std::exception& other) {
      ADD_FAILURE() << "trial " << trial << ": " << other.what() << "\n" << text;
    }
  }
  // Most single-byte damage is caught; some (inside a name or a number) still loads.
  EXPECT_GT(rejected, 1500);
  EXPECT_GT(loaded, 50);
}

}  // namespace
}  // namespace dmiasim

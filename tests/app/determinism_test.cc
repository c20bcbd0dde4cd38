// Determinism of `dmiasim run` (the real binary): the same scenario run twice gives byte-identical
// trajectory.csv, summary.json but for planner_wall_ms, and events.jsonl but for each line's
// wall_ms (those members cut out of the text by key; the rest compared as written), for every
// planner and with dynamic Box2D bodies, a crawler and a mover in one scene.
// One trajectory's SHA-256 is pinned (Box2D's determinism test habit).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/sha256.h"
#include "subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;

// Dynamic bodies bouncing among walls, a crawler and a kinematic mover, all near the diagonal.
constexpr const char* kMixedScenario = R"(name: mixed
seed: 5
dt_s: 0.05
max_steps: 400
cost: {connectivity: 8, metric: unit}
lattice: {width: 20, height: 16}
obstacles:
  - {id: ball, type: dynamic, shape: {circle: 0.6}, pose: {position_m: [6.0, 8.0]},
     dynamic: {velocity_mps: [3.0, 2.0]}}
  - {id: crate, type: dynamic, shape: {box: [1.0, 1.0]}, pose: {position_m: [14.0, 5.0], angle_deg: 20},
     dynamic: {velocity_mps: [-1.5, 2.0], angular_velocity_dps: 45}}
  - {id: worm, type: crawler, crawler: {cells: [[9, 7], [9, 8], [10, 8], [11, 8]], move_probability: 0.5}}
  - {id: patrol, type: waypoints, shape: {box: [0.8, 0.8]},
     waypoints: {points_m: [[4.5, 12.5], [16.5, 3.5]], speed_mps: 2, mode: pingpong}}
robot: {start: [1, 1], goal: [18, 14], speed_mps: 10.0}
)";

// summary.json as written (dump(2), keys sorted) with the one wall-time member removed by key: the
// lines from `  "planner_wall_ms": {` to its closing `  },`. Everything else is compared byte for
// byte. Fails the test when the key is missing (nothing would be removed).
std::string without_wall_member(const std::string& summary_text) {
  const std::string open = "\n  \"planner_wall_ms\": {\n";
  const std::size_t at = summary_text.find(open);
  EXPECT_NE(at, std::string::npos) << "summary.json has no planner_wall_ms";
  if (at == std::string::npos) return summary_text;
  EXPECT_EQ(summary_text.find(open, at + 1), std::string::npos) << "planner_wall_ms twice";
  const std::size_t close = summary_text.find("\n  }", at + open.size());
  EXPECT_NE(close, std::string::npos);
  if (close == std::string::npos) return summary_text;
  std::size_t end = close + 4;  // past "\n  }"
  if (end < summary_text.size() && summary_text[end] == ',') ++end;
  const std::string member = summary_text.substr(at, end - at);
  // The member holds exactly the four documented wall-time numbers.
  for (const char* key : {"\"max_ms\": ", "\"median_ms\": ", "\"p95_ms\": ", "\"total_ms\": "}) {
    EXPECT_NE(member.find(key), std::string::npos) << member;
  }
  EXPECT_EQ(std::count(member.begin(), member.end(), '\n'), 6) << member;
  return summary_text.substr(0, at) + summary_text.substr(end);
}

// events.jsonl as written with each line's `"wall_ms":NUMBER` member (the only wall-time field of
// an event) removed by key; the rest of every line compared byte for byte.
std::string without_wall_ms(const std::string& jsonl) {
  std::istringstream in(jsonl);
  std::string line, out;
  while (std::getline(in, line)) {
    const std::string key = "\"wall_ms\":";
    const std::size_t at = line.find(key);
    EXPECT_NE(at, std::string::npos) << line;
    if (at != std::string::npos) {
      EXPECT_EQ(line.find(key, at + 1), std::string::npos) << line;
      std::size_t end = at + key.size();
      while (end < line.size() && line[end] != ',' && line[end] != '}') ++end;
      EXPECT_TRUE(nlohmann::json::parse(line.substr(at + key.size(), end - at - key.size())).is_number()) << line;
      if (end < line.size() && line[end] == ',') ++end;
      line.erase(at, end - at);
    }
    out += line + "\n";
  }
  return out;
}

class Determinism : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {
 protected:
  void SetUp() override {
    std::string id = std::get<0>(GetParam()) + "_" + std::get<1>(GetParam());
    for (char& c : id) {
      if (c == '/' || c == '.') c = '_';
    }
    dir_ = fs::temp_directory_path() / ("dmiasim_determinism_" + std::to_string(::getpid()) + "_" + id);
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "scratch");
    std::ofstream(dir_ / "mixed.yaml") << kMixedScenario;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string scenario() const {
    const std::string& s = std::get<0>(GetParam());
    return s == "mixed" ? (dir_ / "mixed.yaml").string() : std::string(DMIASIM_SOURCE_DIR) + "/scenarios/" + s;
  }

  fs::path run(const std::string& name) {
    const fs::path out = dir_ / name;
    const sp::Result r =
        sp::run({"run", scenario(), "--out", out.string(), "--planner", std::get<1>(GetParam()), "--frames", "none", "-q"},
                dir_ / "scratch");
    EXPECT_EQ(r.code, 0) << r.err;
    return out;
  }

  fs::path dir_;
};

TEST_P(Determinism, TwoRunsGiveTheSameFiles) {
  const fs::path a = run("a"), b = run("b");
  const std::string traj_a = sp::read_all((a / "trajectory.csv").string());
  EXPECT_GT(std::count(traj_a.begin(), traj_a.end(), '\n'), 2);
  EXPECT_EQ(traj_a, sp::read_all((b / "trajectory.csv").string()));
  // summary.json byte for byte, apart from planner_wall_ms.
  const std::string sum_a = without_wall_member(sp::read_all((a / "summary.json").string()));
  const std::string sum_b = without_wall_member(sp::read_all((b / "summary.json").string()));
  EXPECT_EQ(sum_a, sum_b);
  EXPECT_TRUE(nlohmann::json::accept(sum_a)) << sum_a;  // the rest is still one whole JSON object
  EXPECT_NE(sum_a.find("\"executed\""), std::string::npos);
  // events.jsonl byte for byte, apart from each line's wall_ms.
  const std::string ev_a = without_wall_ms(sp::read_all((a / "events.jsonl").string()));
  EXPECT_FALSE(ev_a.empty());
  EXPECT_EQ(ev_a, without_wall_ms(sp::read_all((b / "events.jsonl").string())));
}

INSTANTIATE_TEST_SUITE_P(
    Planners, Determinism,
    ::testing::Combine(::testing::Values("mixed", "examples/crawler.yaml", "examples/bouncing.yaml"),
                       ::testing::Values("dmia", "ais", "astar", "dstar-lite")),
    [](const ::testing::TestParamInfo<std::tuple<std::string, std::string>>& p) {
      std::string id = std::get<0>(p.param) + "_" + std::get<1>(p.param);
      for (char& c : id) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return id;
    });

// The trajectory of the mixed scene with A* (reached after 53 steps, 1 replan, no collision; it
// was 50 steps, 2 replans, 1 collision before replans went on into the cell ahead):
// Box2D 2.4.1 stepping, rasterisation and planning pinned by hash. A change here means the
// simulation's numbers changed; builds where it was checked: see the commit that last set it.
TEST(DeterminismPinned, MixedSceneTrajectoryHash) {
  const fs::path dir = fs::temp_directory_path() / ("dmiasim_determinism_pinned_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "scratch");
  std::ofstream(dir / "mixed.yaml") << kMixedScenario;
  const sp::Result r = sp::run(
      {"run", (dir / "mixed.yaml").string(), "--out", (dir / "out").string(), "--planner", "astar", "--frames", "none", "-q"},
      dir / "scratch");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string traj = sp::read_all((dir / "out" / "trajectory.csv").string());
  EXPECT_EQ(sha256_hex(traj), "14a8ed893b6e9f4285e1326a5a4163213d0221aed4eed6f8287b2eb4bc44e86c");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dmiasim

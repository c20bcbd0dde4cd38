// The robot in a moving world, through the real binary (README, "The robot"; hostile numbers at
// run time): no reversing after a replan, waits and the two kinds of collision counted
// in summary.json and marked in trajectory.csv, unreachable goals ended before the first step,
// repeated proven no-path answers collapsed, a body that goes non-finite ending the run cleanly.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;

const fs::path kSource = DMIASIM_SOURCE_DIR;

class Robot : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dmiasim_robot_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  sp::Result run(std::vector<std::string> args) const { return sp::run(args, dir_); }

  fs::path dir_;
};

struct Row {
  long step = 0;
  double x_m = 0, y_m = 0;
  int cell_x = 0, cell_y = 0;
  std::string wait;  ///< the `wait` column (empty when the file has none)
};

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, sep)) out.push_back(f);
  return out;
}

std::vector<Row> read_trajectory(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line, ',');
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line, ',');
    Row r;
    r.step = std::stol(f.at(col.at("step")));
    r.x_m = std::stod(f.at(col.at("x_m")));
    r.y_m = std::stod(f.at(col.at("y_m")));
    r.cell_x = std::stoi(f.at(col.at("cell_x")));
    r.cell_y = std::stoi(f.at(col.at("cell_y")));
    if (col.count("wait") != 0) r.wait = f.at(col.at("wait"));
    rows.push_back(r);
  }
  return rows;
}

std::vector<nlohmann::json> read_events(const fs::path& file) {
  std::ifstream in(file);
  std::vector<nlohmann::json> out;
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

/// A binary PGM as written by --dump-lattice: white (255) = occupied, top row first.
struct Pgm {
  int width = 0, height = 0;
  std::vector<unsigned char> px;
  bool occupied(int x, int y) const {
    if (x < 0 || y < 0 || x >= width || y >= height) return false;
    return px[static_cast<std::size_t>(height - 1 - y) * width + x] != 0;
  }
};
Pgm read_pgm(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string magic;
  int maxval = 0;
  Pgm p;
  in >> magic >> p.width >> p.height >> maxval;
  in.get();
  p.px.resize(static_cast<std::size_t>(p.width) * p.height);
  in.read(reinterpret_cast<char*>(p.px.data()), static_cast<std::streamsize>(p.px.size()));
  return p;
}

int sign(double v) { return v > 1e-9 ? 1 : (v < -1e-9 ? -1 : 0); }

/// Reversals after replans in one run folder (written with --dump-lattice). At a planning event
/// of step k the robot stood at p_k between the centre of its cell A (the last centre it reached,
/// the trajectory's cell_x/cell_y) and the neighbour B it was driving to. When B was free (in the
/// event's lattice dump) the robot's next move after the event (before the next event) must go on
/// towards B: a move whose direction is more than 90 degrees from A -> p_k, without reaching B's
/// centre, is a reversal. (When B was occupied the robot cannot go on, and backing into A is
/// allowed; through B's centre the new path may turn any way.)
std::vector<std::string> reversals(const fs::path& run_dir, double cell_m) {
  const std::vector<Row> rows = read_trajectory(run_dir / "trajectory.csv");
  std::vector<std::string> found;
  const std::vector<nlohmann::json> events = read_events(run_dir / "events.jsonl");
  for (std::size_t e = 0; e < events.size(); ++e) {
    const nlohmann::json& ev = events[e];
    const long k = ev.at("step").get<long>();
    // The moves of steps k+1 .. (the next event's step) follow this event's plan; a later event
    // answers for the moves after it.
    const long until = e + 1 < events.size() ? events[e + 1].at("step").get<long>() : static_cast<long>(rows.size()) - 1;
    if (k <= 0 || static_cast<std::size_t>(k) >= rows.size()) continue;
    const Row& r = rows[static_cast<std::size_t>(k)];
    const double ax_m = (r.cell_x + 0.5) * cell_m, ay_m = (r.cell_y + 0.5) * cell_m;
    const double ux = r.x_m - ax_m, uy = r.y_m - ay_m;
    if (std::hypot(ux, uy) < 1e-6 * cell_m) continue;  // at a centre: any direction is a new path
    const int bx = r.cell_x + sign(ux), by = r.cell_y + sign(uy);
    const Pgm lat = read_pgm(run_dir / ev.at("lattice").get<std::string>());
    if (lat.occupied(bx, by)) continue;
    for (std::size_t j = static_cast<std::size_t>(k) + 1; j < rows.size() && static_cast<long>(j) <= until; ++j) {
      const double dx = rows[j].x_m - r.x_m, dy = rows[j].y_m - r.y_m;
      if (std::hypot(dx, dy) < 1e-9) continue;  // waiting
      // Through B's centre and on along a new path is a turn at a centre, not a reversal.
      const bool reached_b = rows[j].cell_x == bx && rows[j].cell_y == by;
      if (dx * ux + dy * uy < 0 && !reached_b) {
        std::ostringstream os;
        os << run_dir.filename().string() << ": event " << ev.at("event") << " at step " << k << ": from ("
           << r.x_m << ", " << r.y_m << ") between cell (" << r.cell_x << ", " << r.cell_y << ") and free ("
           << bx << ", " << by << ") it moved back to (" << rows[j].x_m << ", " << rows[j].y_m << ") at step "
           << rows[j].step;
        found.push_back(os.str());
      }
      break;
    }
  }
  return found;
}

TEST_F(Robot, NeverTurnsBackAfterAReplanWhenTheCellAheadIsFree) {
  struct Case {
    std::string scenario, planner;
    double cell_m;
    int seeds;
  };
  // Robots slower than a cell per step (fig7: 0.3 cells, movers-replan and bouncing 0.5), so
  // replans happen between centres.
  const std::vector<Case> cases = {
      {"scenarios/paper/fig7-crawler.yaml", "dmia", 1.0, 20},
      {"scenarios/paper/fig7-crawler.yaml", "astar", 1.0, 20},
      {"scenarios/examples/movers-replan.yaml", "astar", 1.0, 10},
      {"scenarios/examples/bouncing.yaml", "astar", 1.0, 10},
      {"scenarios/examples/crawler.yaml", "astar", 1.0, 10},
  };
  std::vector<std::string> all;
  long mid_cell_events = 0;
  for (const Case& c : cases) {
    for (int seed = 1; seed <= c.seeds; ++seed) {
      const fs::path out = dir_ / (fs::path(c.scenario).stem().string() + "-" + c.planner + "-" + std::to_string(seed));
      const sp::Result r = run({"run", (kSource / c.scenario).string(), "--planner", c.planner, "--seed",
                                std::to_string(seed), "--frames", "none", "--dump-lattice", "-q", "--out", out.string()});
      ASSERT_EQ(r.code, 0) << r.err;
      for (const std::string& s : reversals(out, c.cell_m)) all.push_back(s);
      const std::vector<Row> rows = read_trajectory(out / "trajectory.csv");
      for (const nlohmann::json& ev : read_events(out / "events.jsonl")) {
        const long k = ev.at("step").get<long>();
        const Row& row = rows.at(static_cast<std::size_t>(k));
        if (std::hypot(row.x_m - (row.cell_x + 0.5), row.y_m - (row.cell_y + 0.5)) > 1e-6) ++mid_cell_events;
      }
      fs::remove_all(out);
    }
  }
  // The check means something only if replans between centres happen.
  EXPECT_GE(mid_cell_events, 10);
  EXPECT_TRUE(all.empty()) << all.size() << " reversals, e.g. " << all.front();
}

// The goal behind a door (a static box a schedule removes at step DOOR) in a wall across the
// room; EXTRA is more obstacles.
std::string door_scenario(int door_step, const std::string& extra, const std::string& robot_extra = "") {
  return R"(name: door
seed: 1
dt_s: 0.1
max_steps: 60
cost: {connectivity: 8, metric: unit}
map:
  rows:
    - "........#......."
    - "........#......."
    - "........#......."
    - "........#......."
    - "........#......."
    - "........#......."
    - "................"
    - "........#......."
obstacles:
  - {id: door, type: static, shape: {box: [1.0, 1.0]}, pose: {position_m: [8.5, 1.5]},
     schedule: [{at_step: )" +
         std::to_string(door_step) + R"(, action: disappear}]}
)" + extra + "robot: {start: [1, 1], goal: [12, 1]" + robot_extra + "}\nplanner: {algorithm: astar}\n";
}

TEST_F(Robot, AWaitIsCountedMarkedAndOneEvent) {
  const std::string scenario = write("door.yaml", door_scenario(10, ""));
  const fs::path out = dir_ / "out";
  const sp::Result r = run({"run", scenario, "--frames", "none", "-q", "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = read_json(out / "summary.json");
  EXPECT_EQ(s["outcome"], "reached");
  // Steps 1-10: no path (the door), and a single planning event for them all (the lattice does
  // not change until the door goes at step 10).
  EXPECT_EQ(s["waits"]["steps"], 10);
  EXPECT_EQ(s["waits"]["no_path_steps"], 10);
  EXPECT_EQ(s["waits"]["occupied_steps"], 0);
  EXPECT_EQ(s["waits"]["infeasible_steps"], 0);
  EXPECT_DOUBLE_EQ(s["waits"]["time_s"].get<double>(), 1.0);
  EXPECT_EQ(s["events"], 2);
  const std::vector<nlohmann::json> events = read_events(out / "events.jsonl");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0]["status"], "no_path");
  EXPECT_EQ(events[1]["trigger"], "blocked");
  EXPECT_EQ(events[1]["step"], 10);
  const std::vector<Row> rows = read_trajectory(out / "trajectory.csv");
  ASSERT_GT(rows.size(), 12u);
  EXPECT_EQ(rows[0].wait, "none");
  for (std::size_t k = 1; k <= 10; ++k) EXPECT_EQ(rows[k].wait, "no_path") << "step " << k;
  for (std::size_t k = 11; k < rows.size(); ++k) EXPECT_EQ(rows[k].wait, "none") << "step " << k;
}

TEST_F(Robot, ABoxSweepingOverTheWaitingRobotIsTheObstaclesCollision) {
  // The door never opens in this run: the robot waits at its start the whole time.
  const std::string scenario = write(
      "sweep.yaml", door_scenario(1000, "  - {id: sweeper, type: waypoints, shape: {box: [0.9, 0.9]},\n"
                                        "     waypoints: {points_m: [[1.5, 4.5], [1.5, 0.5]], speed_mps: 2.0, mode: pingpong}}\n"));
  const fs::path out = dir_ / "out";
  const sp::Result r = run({"run", scenario, "--frames", "none", "-q", "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = read_json(out / "summary.json");
  EXPECT_EQ(s["outcome"], "no_path");
  EXPECT_EQ(s["waits"]["steps"], 60);
  const nlohmann::json& c = s["collisions"];
  EXPECT_GE(c["count"].get<long>(), 2);  // 60 steps at 2 m/s over a 4 m leg: 3 passes
  EXPECT_EQ(c["obstacle"], c["count"]);
  EXPECT_EQ(c["robot"], 0);
  EXPECT_EQ(c["list"].size(), c["count"].get<std::size_t>());
  EXPECT_TRUE(c["list_complete"].get<bool>());
  for (const nlohmann::json& e : c["list"]) {
    EXPECT_EQ(e["obstacle"], "sweeper");
    EXPECT_EQ(e["kind"], "obstacle");
  }
}

TEST_F(Robot, ARobotWiderThanItsCellPlansAroundAPostBesideItsRow) {
  // A robot wider than its cell, the straight row the optimum (no clearance weight), a post in
  // the next row: the planner sees the robot's configuration space, so the robot keeps its
  // radius from the post instead of brushing it on the way.
  const std::string scenario = write("post.yaml", R"(name: post
dt_s: 0.1
max_steps: 60
cost: {connectivity: 8, metric: unit, w_clearance: 0}
lattice: {width: 16, height: 8}
obstacles:
  - {id: post, type: static, shape: {box: [0.8, 0.8]}, pose: {position_m: [8.5, 2.5]}}
robot: {start: [1, 1], goal: [14, 1], radius_m: 0.8}
planner: {algorithm: astar}
)");
  const fs::path out = dir_ / "out";
  const sp::Result r = run({"run", scenario, "--frames", "none", "-q", "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = read_json(out / "summary.json");
  EXPECT_EQ(s["outcome"], "reached");
  EXPECT_EQ(s["collisions"]["count"], 0);
  EXPECT_EQ(s["waits"]["steps"], 0);
  // Every point 0.8 m from the post's cell [8, 9] x [2, 3].
  for (const Row& p : read_trajectory(out / "trajectory.csv")) {
    const double dx = std::max({8.0 - p.x_m, 0.0, p.x_m - 9.0}), dy = std::max({2.0 - p.y_m, 0.0, p.y_m - 3.0});
    EXPECT_GE(std::hypot(dx, dy), 0.8 - 1e-9) << "step " << p.step;
  }
}

TEST_F(Robot, AGoalInAPocketOfTheDepotMapEndsBeforeTheFirstStep) {
  const char* env = std::getenv("DMIASIM_ROS_MAPS_DIR");
  const fs::path maps = env != nullptr ? fs::path(env) : kSource / ".." / "shared" / "data" / "ros-maps";
  if (!fs::exists(maps / "depot.yaml")) {
    GTEST_SKIP() << "nav2's depot map not found at " << maps.string()
                 << " (set DMIASIM_ROS_MAPS_DIR to the folder holding depot.yaml)";
  }
  // Start in the big free region (174,677 cells), goal in a 51-cell pocket at the top edge. The
  // robot is smaller than half a cell, so its footprint is its cell alone (the pocket is too
  // narrow for the 0.22 m default of a ROS map).
  const std::string scenario = write("depot.yaml", "name: depot-pocket\nmax_steps: 20000\nmap: {ros: " +
                                                       fs::absolute(maps / "depot.yaml").string() +
                                                       "}\nrobot: {start: [291, 297], goal: [584, 306], radius_m: 0.02}\n"
                                                       "planner: {algorithm: dmia}\n");
  const fs::path out = dir_ / "out";
  const sp::Result r = run({"run", scenario, "--frames", "none", "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("no_path: the goal (584, 306) can never be reached from the start (291, 297)"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the start's region has 174677 cells, the goal's 51"), std::string::npos) << r.err;
  const nlohmann::json s = read_json(out / "summary.json");
  EXPECT_EQ(s["outcome"], "no_path");
  EXPECT_EQ(s["steps"], 0);
  EXPECT_EQ(s["events"], 0);
  EXPECT_EQ(sp::read_all((out / "events.jsonl").string()), "");
  EXPECT_EQ(read_trajectory(out / "trajectory.csv").size(), 1u);
}

TEST_F(Robot, AFrictionThatWouldMakeBodiesNonFiniteIsRefusedAtLoad) {
  // Friction 1e20 between two colliding balls made their state NaN during the
  // run. The loader now refuses it (friction is limited to [0, 10]); the run-time guard for a body
  // that still goes non-finite is tested on the physics world itself (tests/physics/world_test.cc,
  // which builds the spec directly), since no loadable scenario reaches it any more.
  const std::string scenario = write("nan.yaml", R"(name: nan-balls
dt_s: 0.1
max_steps: 400
lattice: {width: 20, height: 10}
obstacles:
  - {id: a, type: dynamic, shape: {circle: 0.8}, pose: {position_m: [5.0, 5.0]},
     dynamic: {velocity_mps: [4.0, 0.3], friction: 1e20}}
robot: {start: [0, 0], goal: [19, 0], speed_mps: 0.5}
planner: {algorithm: astar}
)");
  const fs::path out = dir_ / "out";
  const sp::Result r = run({"run", scenario, "--frames", "none", "-q", "--out", out.string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("nan.yaml:7:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("obstacles[0].dynamic.friction"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// Each example scenario about moving obstacles replans in at least 18 of seeds 1-20,
// with its own planner, as `compare` reports it.
TEST_F(Robot, EveryMovingObstacleExampleReplansInAtLeast18Of20Seeds) {
  for (const char* name : {"movers-replan", "crawler", "bouncing"}) {
    const fs::path file = kSource / "scenarios" / "examples" / (std::string(name) + ".yaml");
    std::ifstream in(file);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t at = text.find("planner: {algorithm: ");
    ASSERT_NE(at, std::string::npos) << name;
    const std::size_t from = at + std::string("planner: {algorithm: ").size();
    const std::string planner = text.substr(from, text.find('}', from) - from);
    const fs::path out = dir_ / name;
    const sp::Result r = run({"compare", file.string(), "--planners", planner, "--seeds", "1-20", "--out", out.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = read_json(out / "compare.json");
    int replanned = 0, runs = 0;
    for (const nlohmann::json& run : j["runs"]) {
      ++runs;
      if (run["replans"].get<long>() > 0) ++replanned;
    }
    EXPECT_EQ(runs, 20) << name;
    EXPECT_GE(replanned, 18) << name << " with " << planner;
  }
}

TEST_F(Robot, ACrawlerFasterThanASquarePerStepIsRefused) {
  const std::string scenario = write("fast.yaml", R"(dt_s: 0.1
lattice: {width: 8, height: 8}
obstacles:
  - {id: worm, type: crawler, crawler: {cells: [[3, 3], [3, 4]], moves_per_s: 12}}
robot: {start: [0, 0], goal: [7, 7]}
)");
  const sp::Result r = run({"run", scenario, "--frames", "none", "--out", (dir_ / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("fast.yaml:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("obstacles[0].crawler.moves_per_s: 12 squares per second is more than one square per step"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("at most 10 per second"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  // With a shorter step the same pace is allowed.
  const sp::Result ok = run({"run", scenario, "--set", "dt_s=0.05", "--max-steps", "5", "--frames", "none", "-q", "--out",
                             (dir_ / "out").string()});
  EXPECT_EQ(ok.code, 0) << ok.err;
}

}  // namespace
}  // namespace dmiasim

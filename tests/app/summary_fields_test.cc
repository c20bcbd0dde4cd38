// Every derived field of summary.json recomputed from the raw records of the same run
// (events.jsonl, one line per planning event; trajectory.csv, one row per step), through the real
// dmiasim binary: counts, sums, medians (of the sorted values), the nearest-rank p95, wait steps
// by reason, the executed cells and turns.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "records.h"
#include "subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;
namespace rec = testing_records;
using nlohmann::json;

class SummaryFields : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("summary_fields_test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs SCENARIO with the extra arguments and checks every summary field against the records.
  void check_run(const std::string& scenario, const std::vector<std::string>& extra, const std::string& name) {
    const std::string file = scenario.front() == '/' ? scenario : std::string(DMIASIM_SOURCE_DIR) + "/" + scenario;
    std::vector<std::string> args = {"run", file, "--quiet", "--frames",
                                     "none", "--out", (dir_ / name).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const sp::Result r = sp::run(args, dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    const json s = rec::read_json(dir_ / name / "summary.json");
    const std::vector<json> ev = rec::read_jsonl(dir_ / name / "events.jsonl");
    const auto traj = rec::read_csv(dir_ / name / "trajectory.csv");
    ASSERT_FALSE(ev.empty());
    ASSERT_FALSE(traj.empty());

    // Events: counts by trigger and status, sums of the per-event counters.
    long danger = 0, replans = 0, fallbacks = 0, infeasible = 0, evaluations = 0, walk = 0, reach = 0, local = 0,
         exact = 0;
    std::vector<double> evals, walls;
    for (const json& e : ev) {
      danger += e["trigger"] == "danger" ? 1 : 0;
      replans += e["trigger"] != "initial" ? 1 : 0;
      fallbacks += e["global_fallback"].get<bool>() ? 1 : 0;
      infeasible += e["status"] == "infeasible" ? 1 : 0;
      evaluations += e["evaluations"].get<long>();
      walk += e["walk_steps"].get<long>();
      reach += e["reachability_checks"].get<long>();
      local += e["local_searches"].get<long>();
      exact += e["exact_searches"].get<long>();
      evals.push_back(e["evaluations"].get<double>());
      walls.push_back(e["wall_ms"].get<double>());
    }
    EXPECT_EQ(s["events"].get<long>(), static_cast<long>(ev.size())) << name;
    EXPECT_EQ(s["danger_signals"].get<long>(), danger) << name;
    EXPECT_EQ(s["replans"].get<long>(), replans) << name;
    EXPECT_EQ(s["fallbacks"].get<long>(), fallbacks) << name;
    EXPECT_EQ(s["infeasible_events"].get<long>(), infeasible) << name;
    EXPECT_EQ(s["evaluations"]["total"].get<long>(), evaluations) << name;
    EXPECT_EQ(s["evaluations"]["median_per_event"].get<double>(), rec::median(evals)) << name;
    EXPECT_EQ(s["walk_steps"].get<long>(), walk) << name;
    EXPECT_EQ(s["reachability_checks"].get<long>(), reach) << name;
    EXPECT_EQ(s["searches"]["local"].get<long>(), local) << name;
    EXPECT_EQ(s["searches"]["exact"].get<long>(), exact) << name;
    // Wall times: the events print the same doubles the summary is computed from.
    double total_ms = 0.0, max_ms = 0.0;
    for (double w : walls) total_ms += w, max_ms = std::max(max_ms, w);
    EXPECT_NEAR(s["planner_wall_ms"]["total_ms"].get<double>(), total_ms, 1e-9 * std::max(1.0, total_ms)) << name;
    EXPECT_EQ(s["planner_wall_ms"]["median_ms"].get<double>(), rec::median(walls)) << name;
    EXPECT_EQ(s["planner_wall_ms"]["p95_ms"].get<double>(), rec::p95(walls)) << name;
    EXPECT_EQ(s["planner_wall_ms"]["max_ms"].get<double>(), max_ms) << name;

    // Trajectory: the last step and its time; wait steps by reason (step 0 is no step).
    EXPECT_EQ(s["steps"].get<long>(), std::stol(traj.back().at("step"))) << name;
    EXPECT_EQ(s["sim_time_s"].get<double>(), std::stod(traj.back().at("time_s"))) << name;
    long waits = 0, occupied = 0, no_path = 0, infeasible_waits = 0;
    for (std::size_t k = 1; k < traj.size(); ++k) {
      const std::string& w = traj[k].at("wait");
      waits += w != "none" ? 1 : 0;
      occupied += w == "occupied" ? 1 : 0;
      no_path += w == "no_path" ? 1 : 0;
      infeasible_waits += w == "infeasible" ? 1 : 0;
    }
    EXPECT_EQ(s["waits"]["steps"].get<long>(), waits) << name;
    EXPECT_EQ(s["waits"]["occupied_steps"].get<long>(), occupied) << name;
    EXPECT_EQ(s["waits"]["no_path_steps"].get<long>(), no_path) << name;
    EXPECT_EQ(s["waits"]["infeasible_steps"].get<long>(), infeasible_waits) << name;
    const double dt_s = s["scenario"]["dt_s"].get<double>();
    EXPECT_NEAR(s["waits"]["time_s"].get<double>(), static_cast<double>(waits) * dt_s, 1e-9) << name;

    // Executed cells and turns: the start, then each change of the last centre reached (these
    // robots move at most one cell per step, so no entered cell is skipped between two rows).
    long cells = 1, turns = 0;
    int last_dx = 0, last_dy = 0;
    for (std::size_t k = 1; k < traj.size(); ++k) {
      const int dx = std::stoi(traj[k].at("cell_x")) - std::stoi(traj[k - 1].at("cell_x"));
      const int dy = std::stoi(traj[k].at("cell_y")) - std::stoi(traj[k - 1].at("cell_y"));
      if (dx == 0 && dy == 0) continue;
      ASSERT_LE(std::abs(dx), 1) << name << " step " << k;
      ASSERT_LE(std::abs(dy), 1) << name << " step " << k;
      ++cells;
      if (cells > 2 && (dx != last_dx || dy != last_dy)) ++turns;
      last_dx = dx, last_dy = dy;
    }
    EXPECT_EQ(s["executed"]["cells"].get<long>(), cells) << name;
    EXPECT_EQ(s["executed"]["turns"].get<long>(), turns) << name;
    // Collisions: the list holds every one (fewer than 1000 here) and the kinds add up.
    const json& c = s["collisions"];
    EXPECT_EQ(c["count"].get<long>(), c["robot"].get<long>() + c["obstacle"].get<long>()) << name;
    if (c["list_complete"].get<bool>()) {
      EXPECT_EQ(c["list"].size(), c["count"].get<std::size_t>()) << name;
    }
  }

  fs::path dir_;
};

// DMIA-PP on the movers example: several danger replans with different evaluation counts, so a
// median of the unsorted list differs from the true one.
TEST_F(SummaryFields, DmiaOnMoversAreTheRecordsRecomputed) {
  for (const char* seed : {"1", "2", "3"}) {
    check_run("scenarios/examples/movers-replan.yaml", {"--planner", "dmia", "--seed", seed}, std::string("dmia-") + seed);
  }
}

// AIS-PP on the crawler (fig7 at 2 m/s, 0.2 cells per step): replans between centres.
TEST_F(SummaryFields, AisOnTheCrawlerAreTheRecordsRecomputed) {
  check_run("scenarios/paper/fig7-crawler.yaml", {"--planner", "ais", "--seed", "4"}, "ais-fig7");
}

// Runs that wait and collide: the goal behind a door a schedule opens at step 25 (no_path waits,
// one blocked event when it opens), a box sweeping over the waiting robot (collisions of kind
// obstacle), for astar and for dmia; and the two search planners on the examples.
TEST_F(SummaryFields, WaitsCollisionsAndBlockedEventsAreTheRecordsRecomputed) {
  const std::string door = R"(name: door
dt_s: 0.1
max_steps: 80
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
     schedule: [{at_step: 25, action: disappear}]}
  - {id: sweeper, type: waypoints, shape: {box: [0.9, 0.9]},
     waypoints: {points_m: [[1.5, 4.5], [1.5, 0.5]], speed_mps: 2.0, mode: pingpong}}
robot: {start: [1, 1], goal: [12, 1], speed_mps: 4.0}
planner: {algorithm: astar}
)";
  const fs::path file = dir_ / "door.yaml";
  std::ofstream(file) << door;
  for (const char* planner : {"astar", "dmia", "ais"}) {
    check_run(file.string(), {"--planner", planner}, std::string("door-") + planner);
    const json s = rec::read_json(dir_ / (std::string("door-") + planner) / "summary.json");
    EXPECT_GT(s["waits"]["steps"].get<long>(), 0) << planner << ": the run must wait";
    EXPECT_GT(s["collisions"]["count"].get<long>(), 0) << planner << ": the sweeper must hit the robot";
  }
  check_run("scenarios/examples/movers-replan.yaml", {"--planner", "astar", "--seed", "5"}, "astar-movers");
  check_run("scenarios/examples/crawler.yaml", {"--planner", "dstar-lite", "--seed", "2"}, "dstar-crawler");
}

// The output section of the effective scenario says what the run wrote (--frames and
// --dump-lattice win over the file and over a --set of the same key), and scenario_sha256 leaves
// the output section out, so runs that differ only in what they write carry one hash while a
// changed input changes it. static-map.yaml says `frames: events`.
TEST_F(SummaryFields, TheOutputSectionSaysWhatWasWrittenAndStaysOutOfTheHash) {
  const std::string file = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/examples/static-map.yaml";
  auto run = [&](std::vector<std::string> extra, const std::string& name) {
    std::vector<std::string> args = {"run", file, "--quiet", "--out", (dir_ / name).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const sp::Result r = sp::run(args, dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    return rec::read_json(dir_ / name / "summary.json");
  };
  const json plain = run({"--frames", "none"}, "plain");
  const json set_lost = run({"--set", "output.frames=every", "--frames", "none"}, "set-lost");
  const json dumps = run({"--frames", "none", "--dump-lattice"}, "dumps");
  const json set_only = run({"--set", "output.frames=none"}, "set-only");
  const json other_seed = run({"--frames", "none", "--seed", "77"}, "seed");
  for (const json* s : {&plain, &set_lost, &dumps, &set_only, &other_seed}) {
    EXPECT_EQ((*s)["scenario"]["output"]["frames"], "none");
    EXPECT_EQ((*s)["scenario_sha256"].get<std::string>().size(), 64u);
  }
  EXPECT_FALSE(fs::exists(dir_ / "plain" / "frames"));
  EXPECT_EQ(plain["scenario"]["output"]["dump_lattice"], false);
  EXPECT_EQ(dumps["scenario"]["output"]["dump_lattice"], true);
  EXPECT_EQ(plain["scenario_sha256"], set_lost["scenario_sha256"]);
  EXPECT_EQ(plain["scenario_sha256"], dumps["scenario_sha256"]);
  EXPECT_EQ(plain["scenario_sha256"], set_only["scenario_sha256"]);
  EXPECT_NE(plain["scenario_sha256"], other_seed["scenario_sha256"]);
}

}  // namespace
}  // namespace dmiasim

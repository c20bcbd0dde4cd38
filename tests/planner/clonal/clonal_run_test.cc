// The clonal planners' rules as a user meets them, through the real dmiasim binary: an event with
// no feasible antibody is "infeasible" (the robot holds its cell and asks again at the next step,
// trigger "blocked"), never an exact path unless the scenario asks for `fallback: exact`; the
// hybrid runs under its own name; the new planner keys are validated and in summary.json.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../../app/subprocess.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;
using testing_subprocess::Result;

// A 24 x 16 room; a wall at x = 12 from y = 5 up crosses the straight line y = 10. With R = 2 the
// first plan's danger area is the band y = 9..11 along the line, so no detour fits inside it (the
// gap is at y < 5): under the ablation `confine: area` (cells outside the area never change) with
// lattice-line stretches, DMIA-PP finds nothing feasible at every event. With the defaults the
// detour may leave the area.
constexpr const char* kWallScenario = R"(name: clonal-wall
seed: 1
dt_s: 0.1
max_steps: 6
cost: {connectivity: 8, metric: unit, w_distance: 1, w_turn: 1, w_clearance: 1}
map:
  rows:
    - "............#..........."
    - "............#..........."
    - "............#..........."
    - "............#..........."
    - "............#..........."
    - "............#..........."
    - "............#..........."
    - "............#..........."
    - "............#..........."
    - "............#..........."
    - "............#..........."
    - "........................"
    - "........................"
    - "........................"
    - "........................"
    - "........................"
robot: {start: [2, 10], goal: [21, 10]}
planner:
  algorithm: dmia
  dmia: {danger_radius: 2, confine: area, stretch: line}
output: {frames: none}
)";

class ClonalRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dmiasim_clonal_run_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "wall.yaml") << kWallScenario;
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result run(const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"run", (dir_ / "wall.yaml").string(), "--out", (dir_ / out).string(), "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    return testing_subprocess::run(args, dir_);
  }
  std::vector<nlohmann::json> events(const std::string& out) {
    std::vector<nlohmann::json> v;
    std::ifstream in(dir_ / out / "events.jsonl");
    for (std::string line; std::getline(in, line);) v.push_back(nlohmann::json::parse(line));
    return v;
  }
  nlohmann::json summary(const std::string& out) {
    std::ifstream in(dir_ / out / "summary.json");
    return nlohmann::json::parse(in);
  }
  fs::path dir_;
};

TEST_F(ClonalRun, InfeasibleEventsHoldTheRobotAndAskAgain) {
  const Result r = run("dmia", {});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<nlohmann::json> ev = events("dmia");
  ASSERT_GE(ev.size(), 6u);  // the first plan and one "blocked" replan per step
  EXPECT_EQ(ev[0]["trigger"], "initial");
  for (std::size_t i = 0; i < ev.size(); ++i) {
    EXPECT_EQ(ev[i]["planner"], "dmia");
    EXPECT_EQ(ev[i]["status"], "infeasible") << "event " << i;
    EXPECT_EQ(ev[i]["global_fallback"], false) << "event " << i;
    EXPECT_EQ(ev[i]["radius_used"], 2) << "event " << i;  // R fixed
    EXPECT_TRUE(ev[i]["path"].empty()) << "event " << i;   // nothing to drive
    if (i > 0) {
      EXPECT_EQ(ev[i]["trigger"], "blocked") << "event " << i;
      EXPECT_EQ(ev[i]["start"], ev[0]["start"]) << "event " << i;  // the robot held its cell
    }
  }
  const nlohmann::json s = summary("dmia");
  // The run ends at max_steps without moving, on infeasible answers while a path exists: its own
  // outcome, neither timeout (driving) nor no_path (none exists).
  EXPECT_EQ(s["outcome"], "infeasible");
  EXPECT_EQ(s["reachability_checks"], static_cast<long>(ev.size()));  // one flood fill per event, counted
  EXPECT_EQ(s["steps"], 6);
  EXPECT_EQ(s["executed"]["distance"], 0.0);
  // The effective scenario names the operator, the fallback and the widening.
  EXPECT_EQ(s["scenario"]["planner"]["dmia"]["mutation"], "stochastic");
  EXPECT_EQ(s["scenario"]["planner"]["dmia"]["fallback"], "none");
  EXPECT_EQ(s["scenario"]["planner"]["dmia"]["widen"], "none");
  EXPECT_EQ(s["scenario"]["planner"]["dmia"]["confine"], "area");
  EXPECT_EQ(s["scenario"]["planner"]["dmia"]["stretch"], "line");
  EXPECT_EQ(s["scenario"]["planner"]["dmia"]["memory"], "keep");
  EXPECT_EQ(s["scenario"]["planner"]["dmia"]["initial"], "line");
}

TEST_F(ClonalRun, TheInfeasibleBestIsTheNextEventsMemoryCell) {
  // Step 5: the best antibody "will become a new memory cell", feasible or not. Each event after
  // the first starts from the last one's infeasible best (recorded with its violations), so on an
  // unchanging map its first generation is at least as good as where the last event ended.
  const Result r = run("keep", {"--max-steps", "4"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<nlohmann::json> ev = events("keep");
  ASSERT_EQ(ev.size(), 5u);
  for (std::size_t i = 0; i < ev.size(); ++i) {
    ASSERT_EQ(ev[i]["status"], "infeasible");
    EXPECT_FALSE(ev[i]["infeasible_path"].empty()) << i;
    EXPECT_GE(ev[i]["violations"].get<int>(), 1) << i;
    EXPECT_EQ(ev[i]["memory_infeasible"], i > 0) << i;
    if (i == 0) continue;
    const std::vector<double> before = ev[i - 1]["best_f_per_generation"], now = ev[i]["best_f_per_generation"];
    ASSERT_FALSE(before.empty());
    ASSERT_FALSE(now.empty());
    EXPECT_LE(now.front(), before.back()) << i;
  }
  // The ablation `memory: reset` starts every event from the straight line again.
  const Result reset = run("reset", {"--max-steps", "4", "--set", "planner.dmia.memory=reset"});
  ASSERT_EQ(reset.code, 0) << reset.err;
  const std::vector<nlohmann::json> rv = events("reset");
  ASSERT_EQ(rv.size(), 5u);
  for (std::size_t i = 1; i < rv.size(); ++i) {
    EXPECT_EQ(rv[i]["memory_infeasible"], true) << i;  // it was offered, and forgotten
    const std::vector<double> now = rv[i]["best_f_per_generation"];
    ASSERT_FALSE(now.empty());
    // From the line again, its first generation is no better than one from the kept antibody.
    EXPECT_GE(now.front(), ev[i]["best_f_per_generation"].front().get<double>() - 1e-9) << i;
  }
  EXPECT_EQ(summary("reset")["scenario"]["planner"]["dmia"]["memory"], "reset");
}

TEST_F(ClonalRun, WithTheDefaultsTheDetourMayLeaveTheDangerArea) {
  // The same wall under DMIA-PP's defaults (the cut confined to the danger area, the stretch an
  // obstacle-avoiding walk): the robot gets round it, without a search or a fallback.
  const Result r = run("default", {"--set", "planner.dmia.confine=cut", "--set", "planner.dmia.stretch=walk",
                                   "--max-steps", "200"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = summary("default");
  EXPECT_EQ(s["outcome"], "reached");
  EXPECT_EQ(s["searches"]["local"], 0);
  EXPECT_EQ(s["searches"]["exact"], 0);
  EXPECT_EQ(s["fallbacks"], 0);
  EXPECT_GT(s["walk_steps"].get<long>(), 0);
  const std::vector<nlohmann::json> ev = events("default");
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev[0]["status"], "approximate");
  // The first plan's path goes below the wall's end at y = 4, outside the band y = 9..11.
  bool below = false;
  for (const auto& c : ev[0]["path"]) below = below || c[1].get<int>() < 5;
  EXPECT_TRUE(below);
  EXPECT_GE(ev[0]["first_feasible_generation"].get<int>(), 1);  // the line itself crosses the wall
}

TEST_F(ClonalRun, TheExactFallbackOnlyWhenTheScenarioAsks) {
  const Result r = run("fallback", {"--set", "planner.dmia.fallback=exact"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<nlohmann::json> ev = events("fallback");
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev[0]["status"], "approximate");
  EXPECT_EQ(ev[0]["global_fallback"], true);  // counted
  EXPECT_FALSE(ev[0]["path"].empty());
  EXPECT_EQ(summary("fallback")["scenario"]["planner"]["dmia"]["fallback"], "exact");
}

TEST_F(ClonalRun, TheHybridRunsUnderItsOwnName) {
  const Result r = run("hybrid", {"--planner", "dmia-repair", "--max-steps", "60"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<nlohmann::json> ev = events("hybrid");
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev[0]["planner"], "dmia-repair");
  // The hybrid's first plan is one exact search, counted as such (not as a fallback).
  EXPECT_EQ(ev[0]["status"], "exact");
  EXPECT_EQ(ev[0]["exact_searches"], 1);
  EXPECT_EQ(ev[0]["global_fallback"], false);
  EXPECT_EQ(ev[0]["evaluations"], 0);
  const nlohmann::json s = summary("hybrid");
  EXPECT_GE(s["searches"]["exact"].get<long>(), 1);
  EXPECT_EQ(s["planner"], "dmia-repair");
  EXPECT_EQ(s["outcome"], "reached");
}

TEST_F(ClonalRun, BadPlannerKeysAreErrorsThatNameTheKey) {
  {
    const Result r = run("bad1", {"--set", "planner.dmia.mutation=stochastc"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("planner.dmia.mutation"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("did you mean stochastic"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad1"));  // nothing written
  }
  {
    const Result r = run("bad2", {"--set", "planner.ais.fallback=astar"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("planner.ais.fallback"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("allowed: none, exact"), std::string::npos) << r.err;
  }
  {
    // In the file: the error names file:line:col.
    std::string text = kWallScenario;
    const std::string from = "dmia: {danger_radius: 2, confine: area, stretch: line}";
    text.replace(text.find(from), from.size(), "dmia: {danger_radius: 2, widen: wider}");
    std::ofstream(dir_ / "wall.yaml") << text;
    const Result r = run("bad3", {});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("wall.yaml:27:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("planner.dmia.widen"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("allowed: none, feasibility, quality"), std::string::npos) << r.err;
  }
}

// nav2's inflation band priced by the clearance term B (cost/cost.h): with robot.inflation_radius_m
// above the radius, every clonal planner's events and the run's executed path report B in two
// parts, and F adds both: F = w_d distance + w_t turns + w_c (clearance + clearance_band).
TEST_F(ClonalRun, TheInflationBandIsPartOfEveryClonalPlannersF) {
  std::ofstream(dir_ / "band.yaml") << R"(name: clonal-band
seed: 2
dt_s: 0.1
lattice: {cell_m: 0.1}
max_steps: 80
cost: {connectivity: 8, metric: unit, w_distance: 1, w_turn: 0.5, w_clearance: 2}
map:
  rows:
    - "........................"
    - "........................"
    - "........................"
    - "........................"
    - "......############......"
    - "........................"
    - "........................"
    - "........................"
    - "........................"
robot: {start: [1, 6], goal: [22, 2], radius_m: 0.04, inflation_radius_m: 0.45, cost_scaling_factor: 4}
planner: {algorithm: dmia}
output: {frames: none}
)";
  for (const std::string planner : {"dmia", "dmia-repair", "ais"}) {
    const Result r = testing_subprocess::run({"run", (dir_ / "band.yaml").string(), "--out", (dir_ / planner).string(),
                                              "-q", "--planner", planner},
                                             dir_);
    ASSERT_EQ(r.code, 0) << planner << ": " << r.err;
    const nlohmann::json s = summary(planner);
    EXPECT_EQ(s["outcome"], "reached") << planner;
    const nlohmann::json& x = s["executed"];
    ASSERT_TRUE(x.contains("clearance_band")) << planner << ": " << x.dump();
    EXPECT_GT(x["clearance_band"].get<double>(), 0.0) << planner;
    const double f = x["distance"].get<double>() + 0.5 * x["turns"].get<double>() +
                     2.0 * (x["clearance"].get<double>() + x["clearance_band"].get<double>());
    EXPECT_NEAR(x["F"].get<double>(), f, 1e-9) << planner;
    int with_path = 0;
    for (const nlohmann::json& e : events(planner)) {
      if (e["path"].empty()) continue;
      ++with_path;
      const nlohmann::json& c = e["cost"];
      ASSERT_TRUE(c.contains("clearance_band")) << planner << ": " << c.dump();
      EXPECT_NEAR(c["total"].get<double>(),
                  c["distance"].get<double>() + 0.5 * c["turns"].get<double>() +
                      2.0 * (c["clearance"].get<double>() + c["clearance_band"].get<double>()),
                  1e-9)
          << planner;
    }
    EXPECT_GT(with_path, 0) << planner;
  }
}

}  // namespace
}  // namespace dmiasim

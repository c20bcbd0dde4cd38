#include "sim/outputs.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "model/model.h"
#include "sim/scenes.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::size_t line_count(const fs::path& p) {
  const std::string s = slurp(p);
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("dmiasim_outputs_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

ScenarioSpec crossing_spec() {
  MoversSceneDef d;
  d.movers = 2;
  d.width = 32;
  d.height = 32;
  ScenarioSpec s = movers_scene(d);
  ObstacleSpec o;
  o.id = "crossing";
  o.motion = MotionKind::Waypoints;
  o.shape.half_width_m = 0.45;
  o.shape.half_height_m = 0.45;
  o.waypoints.points_m = {Vec2(15.5, 5.5), Vec2(15.5, 0.5)};
  o.waypoints.speed_mps = 2.5;
  o.waypoints.mode = WaypointMode::PingPong;
  o.pose.position_m = o.waypoints.points_m.front();
  s.obstacles.push_back(o);
  return s;
}

nlohmann::json run_into(const Model& m, const fs::path& dir, bool dump_lattice, long* events = nullptr) {
  OutputOptions oo;
  oo.dir = dir.string();
  oo.dump_lattice = dump_lattice;
  oo.version = "test";
  Simulation sim(m, make_scenario_planner(m));
  const nlohmann::json summary = run_and_write(sim, oo);
  if (events != nullptr) *events = sim.state().events;
  return summary;
}

TEST(Outputs, FramesModeNamesAreTheScenarioKeysNames) {
  EXPECT_EQ(frames_mode_named("none"), FramesMode::None);
  EXPECT_EQ(frames_mode_named("events"), FramesMode::Events);
  EXPECT_EQ(frames_mode_named("every"), FramesMode::Every);
  for (const char* bad : {"", "Every", "sometimes", "none ", "events\n"}) EXPECT_FALSE(frames_mode_named(bad)) << bad;
}

TEST(Outputs, OutputOptionsAreTheScenariosOutputSectionWithTheCommandsChoicesOnTop) {
  OutputSpec file;
  file.frames = FramesMode::Events;
  file.dump_lattice = true;
  const OutputOptions kept = output_options(file, {}, "out/x", true, "1.2.3");
  EXPECT_EQ(kept.dir, "out/x");
  EXPECT_TRUE(kept.force);
  EXPECT_EQ(kept.version, "1.2.3");
  EXPECT_EQ(kept.frames, FramesMode::Events);
  EXPECT_TRUE(kept.dump_lattice);
  EXPECT_FALSE(kept.frame_writer);
  const OutputOptions chosen = output_options(file, {FramesMode::Every, false}, "o", false, "v");
  EXPECT_FALSE(chosen.force);
  EXPECT_EQ(chosen.frames, FramesMode::Every);
  EXPECT_FALSE(chosen.dump_lattice);
  file.dump_lattice = false;
  EXPECT_TRUE(output_options(file, {std::nullopt, true}, "o", false, "v").dump_lattice);
  EXPECT_EQ(output_options(file, {std::nullopt, true}, "o", false, "v").frames, FramesMode::Events);
}

TEST(Outputs, WallStats) {
  const WallStats w = wall_stats({5.0, 1.0, 3.0, 2.0, 4.0});
  EXPECT_DOUBLE_EQ(w.total_ms, 15.0);
  EXPECT_DOUBLE_EQ(w.median_ms, 3.0);
  EXPECT_DOUBLE_EQ(w.p95_ms, 5.0);
  EXPECT_DOUBLE_EQ(w.max_ms, 5.0);
  const WallStats even = wall_stats({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(even.median_ms, 2.5);
  std::vector<double> many;
  for (int i = 1; i <= 100; ++i) many.push_back(i);
  EXPECT_DOUBLE_EQ(wall_stats(many).p95_ms, 95.0);
  EXPECT_DOUBLE_EQ(wall_stats({}).max_ms, 0.0);
}

TEST(Outputs, FileStems) {
  PlanEvent ev;
  ev.index = 3;
  ev.step = 16;
  EXPECT_EQ(event_stem(ev), "event_0003_step_00016");
  EXPECT_EQ(step_stem(0), "step_00000");
  EXPECT_EQ(step_stem(123456), "step_123456");
}

TEST(Outputs, EventLineHasEveryField) {
  PlanEvent ev;
  ev.index = 2;
  ev.step = 7;
  ev.time_s = 0.7;
  ev.trigger = Trigger::Danger;
  ev.planner = "astar";
  ev.danger.points = {{3, 4}};
  ev.danger.path_indices = {2};
  ev.danger.radius = 4;
  ev.result.status = PlanStatus::Exact;
  ev.result.path = {{1, 1}, {2, 2}};
  ev.result.cost.distance = 1;
  ev.result.cost.total = 1;
  ev.result.wall_ms = 0.25;
  const nlohmann::json j = event_json(ev, "");
  for (const char* key : {"step", "time_s", "trigger", "danger_points", "danger_radius", "planner", "status", "wall_ms",
                          "iterations", "generations", "radius_used", "global_fallback", "best_f_per_generation",
                          "path", "cost", "lattice"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["trigger"], "danger");
  EXPECT_EQ(j["status"], "exact");
  EXPECT_EQ(j["danger_points"], nlohmann::json::parse("[[3,4]]"));
  EXPECT_EQ(j["path"], nlohmann::json::parse("[[1,1],[2,2]]"));
  EXPECT_TRUE(j["lattice"].is_null());
  EXPECT_EQ(event_json(ev, "lattice/x.pgm")["lattice"], "lattice/x.pgm");
  EXPECT_EQ(j["cost"]["total"], 1.0);
}

TEST(Outputs, RunWritesEveryFileAndMovesTheFolderInPlace) {
  const Model m = compile(crossing_spec());
  const fs::path dir = scratch("run");
  long events = 0;
  const nlohmann::json summary = run_into(m, dir, true, &events);
  ASSERT_TRUE(fs::is_directory(dir));
  EXPECT_FALSE(fs::exists(dir.string() + ".tmp-" + std::to_string(::getpid())));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "summary.json")), summary);
  EXPECT_EQ(line_count(dir / "events.jsonl"), static_cast<std::size_t>(events));
  const long steps = summary["steps"].get<long>();
  EXPECT_EQ(line_count(dir / "trajectory.csv"), static_cast<std::size_t>(steps + 2));  // header + steps 0..N
  EXPECT_EQ(slurp(dir / "trajectory.csv").substr(0, 40), "step,time_s,x_m,y_m,cell_x,cell_y,wait\n0");
  std::size_t pgms = 0;
  for (const auto& e : fs::directory_iterator(dir / "lattice")) {
    if (e.path().extension() == ".pgm") ++pgms;
  }
  EXPECT_EQ(pgms, static_cast<std::size_t>(events));
  EXPECT_TRUE(fs::exists(dir / "lattice" / "event_0000_step_00000.pgm"));
  EXPECT_FALSE(fs::exists(dir / "frames"));

  EXPECT_EQ(summary["outcome"], "reached");
  EXPECT_EQ(summary["events"], events);
  EXPECT_EQ(summary["replans"], events - 1);
  EXPECT_EQ(summary["planner"], "astar");
  EXPECT_EQ(summary["scenario_sha256"].get<std::string>().size(), 64u);
  for (const char* key : {"version", "scenario_file", "scenario", "seed", "sim_time_s", "collisions", "danger_signals",
                          "executed", "planner_wall_ms", "waits", "outcome_reason"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  for (const char* key : {"distance", "turns", "clearance", "F"}) EXPECT_TRUE(summary["executed"].contains(key)) << key;
  for (const char* key : {"total_ms", "median_ms", "p95_ms", "max_ms"}) {
    EXPECT_TRUE(summary["planner_wall_ms"].contains(key)) << key;
  }
  EXPECT_EQ(summary["collisions"]["count"], summary["collisions"]["list"].size());
  fs::remove_all(dir.parent_path());
}

TEST(Outputs, TwoRunsAreByteIdenticalButForWallTimes) {
  const Model m = compile(crossing_spec());
  const fs::path a = scratch("a"), b = scratch("b");
  nlohmann::json sa = run_into(m, a, false), sb = run_into(m, b, false);
  EXPECT_EQ(slurp(a / "trajectory.csv"), slurp(b / "trajectory.csv"));
  sa.erase("planner_wall_ms");
  sb.erase("planner_wall_ms");
  EXPECT_EQ(sa.dump(), sb.dump());
  // events.jsonl: equal once wall_ms is dropped from each line.
  std::istringstream la(slurp(a / "events.jsonl")), lb(slurp(b / "events.jsonl"));
  std::string x, y;
  while (std::getline(la, x)) {
    ASSERT_TRUE(static_cast<bool>(std::getline(lb, y)));
    nlohmann::json jx = nlohmann::json::parse(x), jy = nlohmann::json::parse(y);
    jx.erase("wall_ms");
    jy.erase("wall_ms");
    EXPECT_EQ(jx, jy);
  }
  fs::remove_all(a.parent_path());
}

TEST(Outputs, ExistingFolderIsKeptWithoutForceAndReplacedWithIt) {
  const Model m = compile(crossing_spec());
  const fs::path dir = scratch("exists");
  fs::create_directories(dir);
  std::ofstream(dir / "keep.txt") << "old";
  std::ofstream(dir / "summary.json") << "{}";  // an earlier output: the only kind --force replaces
  EXPECT_THROW(run_into(m, dir, false), OutputError);
  EXPECT_TRUE(fs::exists(dir / "keep.txt"));
  EXPECT_FALSE(fs::exists(dir.string() + ".tmp-" + std::to_string(::getpid())));

  OutputOptions oo;
  oo.dir = dir.string();
  oo.force = true;
  Simulation sim(m, make_scenario_planner(m));
  run_and_write(sim, oo);
  EXPECT_FALSE(fs::exists(dir / "keep.txt"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  fs::remove_all(dir.parent_path());
}

TEST(Outputs, FramesGoThroughTheFrameWriter) {
  MoversSceneDef d;
  d.movers = 1;
  d.width = 16;
  d.height = 16;
  const Model m = compile(movers_scene(d));
  const fs::path dir = scratch("frames");
  std::vector<std::string> names;
  OutputOptions oo;
  oo.dir = dir.string();
  oo.frames = FramesMode::Every;
  oo.frame_writer = [&names](const Snapshot& snap, const std::string& path) {
    names.push_back(fs::path(path).filename().string());
    std::ofstream(path) << snap.step;
  };
  Simulation sim(m, make_scenario_planner(m));
  run_and_write(sim, oo);
  const long steps = sim.state().step;
  ASSERT_EQ(names.size(), static_cast<std::size_t>(steps + 1 + 1));  // every step + the one event
  EXPECT_EQ(names[0], "event_0000_step_00000.png");
  EXPECT_EQ(names[1], "step_00000.png");
  EXPECT_EQ(names.back(), step_stem(steps) + ".png");
  for (long k = 0; k <= steps; ++k) EXPECT_TRUE(fs::exists(dir / "frames" / (step_stem(k) + ".png"))) << k;
  fs::remove_all(dir.parent_path());
}

}  // namespace
}  // namespace dmiasim

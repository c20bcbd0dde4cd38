// Scenario loader: a full scenario, every default, each kind of error with its exact message,
// and the spec_to_json round trip.
#include "scenario/loader.h"
#include "../planner/clonal/spec_params.h"
#include "planner/factory.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

/// The smallest valid scenario: an 8 x 8 empty lattice.
const char* const kMinimal = "lattice: {width: 8, height: 8}\nrobot: {start: [0, 0], goal: [7, 7]}\n";

std::string error_of(std::string_view yaml, const Overrides& overrides = {}) {
  try {
    load_scenario_text(yaml, "t.yaml", "", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(loaded)";
}

/// kMinimal plus `extra` lines.
std::string with(const std::string& extra) { return std::string(kMinimal) + extra; }

const char* const kFull = R"(name: crawler-demo
description: every kind of obstacle
seed: 7
lattice: {width: 12, height: 6, cell_m: 0.5}
dt_s: 0.05
max_steps: 400
cost: {connectivity: 4, metric: octile, w_distance: 2, w_turn: 0.5, w_clearance: 3}
map:
  rows:
    - "............"
    - "..##........"
    - "..@@...O...."
    - "............"
    - "......TW...."
    - "............"
obstacles:
  - {id: wall1, type: static, shape: {polygon: [[1,1],[5,1],[5,3],[3,2],[1,3]]}}
  - {id: box1, type: static, shape: {box: [2, 1]}, pose: {position_m: [10, 4], angle_deg: 30}}
  - {id: disc, type: velocity, shape: {circle: 0.8}, pose: {position_m: [3,3]}, velocity_mps: [1, 0], angular_velocity_dps: 15}
  - {id: patrol, type: waypoints, shape: {box: [1,1]}, waypoints: {points_m: [[2,2],[8,2]], speed_mps: 2, mode: pingpong}}
  - {id: ball, type: dynamic, shape: {circle: 0.5}, pose: {position_m: [5,5]}, dynamic: {velocity_mps: [3,1], restitution: 0.9, friction: 0.1, density_kgpm2: 2}}
  - {id: worm, type: crawler, crawler: {cells: [[5,5],[5,4],[4,4]], move_probability: 0.25},
     schedule: [{at_step: 3, action: jump, cells: [[9,0],[10,0],[11,0]]}]}
  - {id: late, type: static, shape: {box: [1,1]}, pose: {position_m: [7,7]}, present: false,
     schedule: [{at_step: 30, action: disappear}, {at_s: 1.0, action: jump, pose: {position_m: [8,7]}}, {at_step: 7, action: appear}]}
robot: {start: [0, 0], goal: [11, 5], speed_mps: 4, radius_m: 0.2, sensor_range_m: 3}
planner:
  algorithm: ais
  dmia: {clones: 40, population: 30, selected: 5, clonal_rate: 0.8, mutation_rate: 0.3, crossover_rate: 0.1, stall_generations: 12, max_generations: 200, budget_ms: 50, infeasible_penalty: 500, danger_radius: 3, max_radius: 20, splice_radius: 90}
  ais: {clones: 41, population: 31, selected: 6, clonal_rate: 0.7, mutation_rate: 0.4, crossover_rate: 0.15, stall_generations: 13, max_generations: 201, budget_ms: 51, infeasible_penalty: 501}
output: {frames: every, frame_width_px: 640, pixels_per_cell: 8, dump_lattice: true}
expect: {outcome: reached, collisions_max: 0, replans_min: 1, replans_max: 20, f_max: 80, steps_max: 300}
)";

TEST(ScenarioLoader, FullScenarioFillsEveryField) {
  const ScenarioSpec s = load_scenario_text(kFull, "full.yaml", "");
  EXPECT_EQ(s.name, "crawler-demo");
  EXPECT_EQ(s.description, "every kind of obstacle");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.width, 12);
  EXPECT_EQ(s.height, 6);
  EXPECT_EQ(s.cell_m, 0.5);
  EXPECT_EQ(s.dt_s, 0.05);
  EXPECT_EQ(s.max_steps, 400);
  EXPECT_EQ(s.cost.connectivity, Connectivity::Four);
  EXPECT_EQ(s.cost.metric, Metric::Octile);
  EXPECT_EQ(s.cost.weights.distance, 2.0);
  EXPECT_EQ(s.cost.weights.turn, 0.5);
  EXPECT_EQ(s.cost.weights.clearance, 3.0);

  // Rows are top first: row 1 of the file is y = 4; '#', '@', 'O', 'T', 'W' block.
  EXPECT_EQ(s.map.format, "ascii");
  ASSERT_EQ(s.map.blocked.size(), 72u);
  auto blocked = [&](int x, int y) { return s.map.blocked[static_cast<std::size_t>(y * 12 + x)] != 0; };
  EXPECT_TRUE(blocked(2, 4));
  EXPECT_TRUE(blocked(3, 4));
  EXPECT_TRUE(blocked(2, 3));
  EXPECT_TRUE(blocked(7, 3));
  EXPECT_TRUE(blocked(6, 1));
  EXPECT_TRUE(blocked(7, 1));
  EXPECT_FALSE(blocked(0, 0));
  EXPECT_FALSE(blocked(2, 5));
  int count = 0;
  for (auto b : s.map.blocked) count += b;
  EXPECT_EQ(count, 7);

  ASSERT_EQ(s.obstacles.size(), 7u);
  const ObstacleSpec& wall = s.obstacles[0];
  EXPECT_EQ(wall.id, "wall1");
  EXPECT_EQ(wall.motion, MotionKind::Static);
  EXPECT_EQ(wall.shape.kind, ShapeKind::Polygon);
  ASSERT_EQ(wall.shape.vertices_m.size(), 5u);
  EXPECT_EQ(wall.shape.vertices_m[3], Vec2(3, 2));
  EXPECT_EQ(wall.loc.line, 17);
  EXPECT_EQ(wall.loc.col, 5);

  const ObstacleSpec& box = s.obstacles[1];
  EXPECT_EQ(box.shape.kind, ShapeKind::Box);
  EXPECT_EQ(box.shape.half_width_m, 1.0);
  EXPECT_EQ(box.shape.half_height_m, 0.5);
  EXPECT_EQ(box.pose.position_m, Vec2(10, 4));
  EXPECT_EQ(box.pose.angle_deg, 30.0);

  const ObstacleSpec& disc = s.obstacles[2];
  EXPECT_EQ(disc.motion, MotionKind::Velocity);
  EXPECT_EQ(disc.shape.kind, ShapeKind::Circle);
  EXPECT_EQ(disc.shape.radius_m, 0.8);
  EXPECT_EQ(disc.velocity_mps, Vec2(1, 0));
  EXPECT_EQ(disc.angular_velocity_dps, 15.0);

  const ObstacleSpec& patrol = s.obstacles[3];
  EXPECT_EQ(patrol.motion, MotionKind::Waypoints);
  ASSERT_EQ(patrol.waypoints.points_m.size(), 2u);
  EXPECT_EQ(patrol.waypoints.speed_mps, 2.0);
  EXPECT_EQ(patrol.waypoints.mode, WaypointMode::PingPong);
  EXPECT_EQ(patrol.pose.position_m, Vec2(2, 2));  // the first waypoint

  const ObstacleSpec& ball = s.obstacles[4];
  EXPECT_EQ(ball.motion, MotionKind::Dynamic);
  EXPECT_EQ(ball.dynamic.velocity_mps, Vec2(3, 1));
  EXPECT_EQ(ball.dynamic.restitution, 0.9);
  EXPECT_EQ(ball.dynamic.friction, 0.1);
  EXPECT_EQ(ball.dynamic.density_kgpm2, 2.0);

  const ObstacleSpec& worm = s.obstacles[5];
  EXPECT_EQ(worm.motion, MotionKind::Crawler);
  EXPECT_EQ(worm.crawler.cells, (std::vector<Cell>{{5, 5}, {5, 4}, {4, 4}}));
  EXPECT_EQ(worm.crawler.move_probability, 0.25);
  ASSERT_EQ(worm.schedule.size(), 1u);
  EXPECT_EQ(worm.schedule[0].cells, (std::vector<Cell>{{9, 0}, {10, 0}, {11, 0}}));

  // Schedules are sorted by step; at_s 1.0 with dt_s 0.05 is step 20.
  const ObstacleSpec& late = s.obstacles[6];
  EXPECT_FALSE(late.present);
  ASSERT_EQ(late.schedule.size(), 3u);
  EXPECT_EQ(late.schedule[0].step, 7);
  EXPECT_EQ(late.schedule[0].action, ScheduleAction::Appear);
  EXPECT_EQ(late.schedule[1].step, 20);
  EXPECT_EQ(late.schedule[1].action, ScheduleAction::Jump);
  EXPECT_EQ(late.schedule[1].pose.position_m, Vec2(8, 7));
  EXPECT_EQ(late.schedule[2].step, 30);
  EXPECT_EQ(late.schedule[2].action, ScheduleAction::Disappear);

  EXPECT_EQ(s.robot.start, (Cell{0, 0}));
  EXPECT_EQ(s.robot.goal, (Cell{11, 5}));
  EXPECT_EQ(s.robot.speed_mps, 4.0);
  EXPECT_EQ(s.robot.radius_m, 0.2);
  EXPECT_EQ(s.robot.sensor_range_m, 3.0);

  EXPECT_EQ(s.planner.algorithm, "ais");
  EXPECT_EQ(dmia_of(s.planner).clones, 40);
  EXPECT_EQ(dmia_of(s.planner).population, 30);
  EXPECT_EQ(dmia_of(s.planner).selected, 5);
  EXPECT_EQ(dmia_of(s.planner).clonal_rate, 0.8);
  EXPECT_EQ(dmia_of(s.planner).mutation_rate, 0.3);
  EXPECT_EQ(dmia_of(s.planner).crossover_rate, 0.1);
  EXPECT_EQ(dmia_of(s.planner).stall_generations, 12);
  EXPECT_EQ(dmia_of(s.planner).max_generations, 200);
  EXPECT_EQ(dmia_of(s.planner).budget_ms, 50.0);
  EXPECT_EQ(dmia_of(s.planner).infeasible_penalty, 500.0);
  EXPECT_EQ(dmia_of(s.planner).danger_radius, 3);
  EXPECT_EQ(dmia_of(s.planner).max_radius, 20);
  EXPECT_EQ(dmia_of(s.planner).splice_radius, 90);
  EXPECT_EQ(ais_of(s.planner).clones, 41);
  EXPECT_EQ(ais_of(s.planner).population, 31);
  EXPECT_EQ(ais_of(s.planner).selected, 6);
  EXPECT_EQ(ais_of(s.planner).clonal_rate, 0.7);
  EXPECT_EQ(ais_of(s.planner).mutation_rate, 0.4);
  EXPECT_EQ(ais_of(s.planner).crossover_rate, 0.15);
  EXPECT_EQ(ais_of(s.planner).stall_generations, 13);
  EXPECT_EQ(ais_of(s.planner).max_generations, 201);
  EXPECT_EQ(ais_of(s.planner).budget_ms, 51.0);
  EXPECT_EQ(ais_of(s.planner).infeasible_penalty, 501.0);

  EXPECT_EQ(s.output.frames, FramesMode::Every);
  EXPECT_EQ(s.output.frame_width_px, 640);
  EXPECT_EQ(s.output.pixels_per_cell, 8);
  EXPECT_TRUE(s.output.dump_lattice);

  EXPECT_EQ(s.expect.outcome, "reached");
  EXPECT_EQ(s.expect.collisions_max, 0);
  EXPECT_EQ(s.expect.replans_min, 1);
  EXPECT_EQ(s.expect.replans_max, 20);
  EXPECT_EQ(s.expect.f_max, 80.0);
  EXPECT_EQ(s.expect.steps_max, 300);
  EXPECT_TRUE(s.expect.any());

  EXPECT_EQ(s.source_file, "full.yaml");
  EXPECT_EQ(s.source_text, kFull);
}

TEST(ScenarioLoader, EveryDefault) {
  const ScenarioSpec s = load_scenario_text(kMinimal, "dir/minimal.yaml", "");
  EXPECT_EQ(s.name, "minimal");  // the file's stem
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.width, 8);
  EXPECT_EQ(s.height, 8);
  EXPECT_EQ(s.cell_m, 1.0);
  EXPECT_EQ(s.dt_s, 0.1);
  EXPECT_EQ(s.max_steps, 1000);
  EXPECT_EQ(s.cost.connectivity, Connectivity::Eight);
  EXPECT_EQ(s.cost.metric, Metric::Unit);
  EXPECT_EQ(s.cost.weights.distance, 1.0);
  EXPECT_EQ(s.cost.weights.turn, 1.0);
  EXPECT_EQ(s.cost.weights.clearance, 1.0);
  EXPECT_EQ(s.map.format, "");
  EXPECT_TRUE(s.map.rows.empty());
  EXPECT_TRUE(s.map.file.empty());
  EXPECT_EQ(s.map.blocked, std::vector<std::uint8_t>(64, 0));
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_DOUBLE_EQ(s.robot.speed_mps, 10.0);  // one cell (1 m) per step (0.1 s)
  EXPECT_DOUBLE_EQ(s.robot.radius_m, 0.3);
  EXPECT_EQ(s.robot.sensor_range_m, 0.0);
  EXPECT_EQ(s.robot.loc.line, 2);
  EXPECT_EQ(s.planner.algorithm, "dmia");
  const DmiaParams d;
  EXPECT_EQ(dmia_of(s.planner).clones, d.clones);
  EXPECT_EQ(dmia_of(s.planner).population, 50);
  EXPECT_EQ(dmia_of(s.planner).selected, 10);
  EXPECT_EQ(dmia_of(s.planner).clonal_rate, 0.9);
  EXPECT_EQ(dmia_of(s.planner).mutation_rate, 0.2);
  EXPECT_EQ(dmia_of(s.planner).crossover_rate, 0.2);
  EXPECT_EQ(dmia_of(s.planner).stall_generations, 10);
  EXPECT_EQ(dmia_of(s.planner).max_generations, 300);
  EXPECT_EQ(dmia_of(s.planner).budget_ms, 0.0);
  EXPECT_EQ(dmia_of(s.planner).infeasible_penalty, 1000.0);
  EXPECT_EQ(dmia_of(s.planner).danger_radius, 4);
  EXPECT_EQ(dmia_of(s.planner).max_radius, 64);
  EXPECT_EQ(dmia_of(s.planner).splice_radius, 0);  // auto
  EXPECT_EQ(ais_of(s.planner).clones, 50);
  EXPECT_EQ(s.output.frames, FramesMode::Events);
  EXPECT_EQ(s.output.frame_width_px, 800);
  EXPECT_EQ(s.output.pixels_per_cell, 0);
  EXPECT_FALSE(s.output.dump_lattice);
  EXPECT_FALSE(s.expect.any());
}

TEST(ScenarioLoader, ObstacleDefaults) {
  const ScenarioSpec s = load_scenario_text(with(R"(obstacles:
  - {id: a, shape: {box: [1, 2]}}
  - {id: b, type: waypoints, shape: {circle: 1}, waypoints: {points_m: [[3, 4]]}}
  - {id: c, type: dynamic, shape: {circle: 1}}
  - {id: d, type: crawler, crawler: {cells: [[1, 1]]}}
)"),
                                            "t.yaml", "");
  ASSERT_EQ(s.obstacles.size(), 4u);
  EXPECT_EQ(s.obstacles[0].motion, MotionKind::Static);
  EXPECT_TRUE(s.obstacles[0].present);
  EXPECT_EQ(s.obstacles[0].pose.position_m, Vec2(0, 0));
  EXPECT_EQ(s.obstacles[0].pose.angle_deg, 0.0);
  EXPECT_EQ(s.obstacles[1].waypoints.speed_mps, 1.0);
  EXPECT_EQ(s.obstacles[1].waypoints.mode, WaypointMode::Loop);
  EXPECT_EQ(s.obstacles[1].pose.position_m, Vec2(3, 4));
  EXPECT_EQ(s.obstacles[2].dynamic.restitution, 1.0);
  EXPECT_EQ(s.obstacles[2].dynamic.friction, 0.0);
  EXPECT_EQ(s.obstacles[2].dynamic.density_kgpm2, 1.0);
  EXPECT_EQ(s.obstacles[2].dynamic.velocity_mps, Vec2(0, 0));
  EXPECT_EQ(s.obstacles[3].crawler.move_probability, 0.5);
}

TEST(ScenarioLoader, RobotDefaultsFollowCellAndStep) {
  const ScenarioSpec s = load_scenario_text(
      "lattice: {width: 4, height: 4, cell_m: 0.5}\ndt_s: 0.25\nrobot: {start: [0, 0], goal: [3, 3]}\n", "t.yaml", "");
  EXPECT_DOUBLE_EQ(s.robot.speed_mps, 2.0);
  EXPECT_DOUBLE_EQ(s.robot.radius_m, 0.15);
}

TEST(ScenarioLoader, AtSecondsIsTheFirstStepAtOrAfter) {
  auto step_of = [](const std::string& at_s, const std::string& dt_s) {
    const ScenarioSpec s = load_scenario_text(
        with("dt_s: " + dt_s + "\nobstacles: [{id: a, shape: {circle: 1}, schedule: [{at_s: " + at_s + ", action: disappear}]}]\n"),
        "t.yaml", "");
    return s.obstacles[0].schedule[0].step;
  };
  EXPECT_EQ(step_of("2.0", "0.1"), 20);  // 2.0 / 0.1 is 20.000000000000004 in doubles
  EXPECT_EQ(step_of("0.3", "0.1"), 3);
  EXPECT_EQ(step_of("0.31", "0.1"), 4);
  EXPECT_EQ(step_of("0", "0.1"), 0);
  EXPECT_EQ(step_of("0.7", "0.1"), 7);
  EXPECT_EQ(step_of("1", "0.3"), 4);
}

TEST(ScenarioLoader, BomAndCrlfLoad) {
  const std::string crlf = "\xEF\xBB\xBFname: x\r\nlattice: {width: 3, height: 2}\r\nmap:\r\n  rows: [\"...\", \".#.\"]\r\n"
                           "robot: {start: [0, 0], goal: [2, 1]}\r\n";
  const ScenarioSpec s = load_scenario_text(crlf, "t.yaml", "");
  EXPECT_EQ(s.name, "x");
  EXPECT_EQ(s.map.rows[1], ".#.");
  EXPECT_EQ(s.map.blocked, (std::vector<std::uint8_t>{0, 1, 0, 0, 0, 0}));
  // Positions after a BOM still count from column 1.
  EXPECT_EQ(error_of("\xEF\xBB\xBFseeed: 1\n"), "t.yaml:1:1: seeed: unknown key; did you mean seed?");
}

TEST(ScenarioLoader, SpecToJsonRoundTrips) {
  const ScenarioSpec a = load_scenario_text(kFull, "full.yaml", "");
  const nlohmann::json ja = spec_to_json(a);
  const ScenarioSpec b = load_scenario_text(ja.dump(2), "full.yaml", "");
  EXPECT_EQ(spec_to_json(b), ja);
  // Spot checks that the reload really carried the values (not just the same omissions).
  EXPECT_EQ(b.obstacles[6].schedule[1].step, 20);
  EXPECT_EQ(b.obstacles[1].shape.half_width_m, 1.0);
  EXPECT_EQ(b.map.rows, a.map.rows);
  EXPECT_EQ(b.map.blocked, a.map.blocked);
  EXPECT_EQ(b.robot.speed_mps, 4.0);
  EXPECT_EQ(b.expect.f_max, 80.0);
  EXPECT_EQ(ais_of(b.planner).crossover_rate, 0.15);
  EXPECT_EQ(ja["map"]["rows"][1], "..##........");
  EXPECT_EQ(ja["obstacles"][1]["shape"]["box"], nlohmann::json::array({2.0, 1.0}));
  EXPECT_EQ(ja["obstacles"][6]["schedule"][1]["at_step"], 20);
  EXPECT_FALSE(ja["obstacles"][0].contains("velocity_mps"));

  // The minimal scenario: every default written out, and it reloads to the same.
  const nlohmann::json jm = spec_to_json(load_scenario_text(kMinimal, "m.yaml", ""));
  EXPECT_EQ(jm["robot"]["speed_mps"], 10.0);
  EXPECT_EQ(jm["planner"]["dmia"]["danger_radius"], 4);
  EXPECT_EQ(jm["planner"]["dmia"]["splice_radius"], "auto");
  EXPECT_EQ(ja["planner"]["dmia"]["splice_radius"], 90);
  EXPECT_EQ(jm["expect"], nlohmann::json::object());
  EXPECT_FALSE(jm.contains("map"));
  EXPECT_EQ(spec_to_json(load_scenario_text(jm.dump(), "m.yaml", "")), jm);
}

// ---- errors: each kind with its exact message ----------------------------------------------

TEST(ScenarioLoaderErrors, YamlSyntax) {
  EXPECT_EQ(error_of("lattice: {width: 8, height: 8\nrobot: x\n"),
            "t.yaml:2:6: YAML syntax error: end of map flow not found; check the indentation, quotes and brackets here");
  EXPECT_EQ(error_of("a: b\n c: d\n"),
            "t.yaml:2:3: YAML syntax error: illegal map value; check the indentation, quotes and brackets here");
}

TEST(ScenarioLoaderErrors, TopLevel) {
  EXPECT_EQ(error_of(""), "t.yaml: the scenario is empty; write at least lattice (or map) and robot");
  // An override (run --set, --frames, sweep's frames mode) does not make an empty file a scenario.
  EXPECT_EQ(error_of("", {{"output.frames", "none"}}),
            "t.yaml: the scenario is empty; write at least lattice (or map) and robot");
  EXPECT_EQ(error_of("# only a comment\n", {{"seed", "3"}, {"lattice.width", "8"}}),
            "t.yaml: the scenario is empty; write at least lattice (or map) and robot");
  EXPECT_EQ(error_of("- 1\n- 2\n"),
            "t.yaml:1:1: expected a map of keys at the top level, got a list; start the file with keys such as lattice:, map:, robot:");
  EXPECT_EQ(error_of("lattice: {width: 8, height: 8}\n"),
            "t.yaml:1:1: robot: missing required key; add robot: {start: [x, y], goal: [x, y]}");
  EXPECT_EQ(error_of(with("---\nseed: 2\n")),
            "t.yaml:3:1: more than one YAML document; a scenario is one document: remove the '---' and what follows it");
}

TEST(ScenarioLoaderErrors, UnknownKeys) {
  EXPECT_EQ(error_of(with("planner: {dmia: {danger_radus: 3}}\n")),
            "t.yaml:3:18: planner.dmia.danger_radus: unknown key; did you mean danger_radius?");
  EXPECT_EQ(error_of(with("colour: red\n")),
            "t.yaml:3:1: colour: unknown key; allowed keys: name, description, seed, lattice, dt_s, max_steps, cost, map, "
            "obstacles, robot, planner, output, expect");
  EXPECT_EQ(error_of(with("seed: 1\nseed: 2\n")), "t.yaml:4:1: seed: repeated key (first at line 3); give each key once");
  EXPECT_EQ(error_of(with("obstacles: [{id: a, shape: {circle: 1}, velocity_mps: [1, 0]}]\n")),
            "t.yaml:3:41: obstacles[0].velocity_mps: not used by an obstacle of type static; allowed for static: id, type, "
            "present, schedule, shape, pose");
}

TEST(ScenarioLoaderErrors, WrongTypes) {
  EXPECT_EQ(error_of(with("seed: abc\n")), "t.yaml:3:7: seed: expected an integer, got 'abc'; allowed: an integer in [0, 18446744073709551615]");
  EXPECT_EQ(error_of(with("dt_s: [1]\n")), "t.yaml:3:7: dt_s: expected a number, got a list; allowed: a number in [1e-06, 1e+03]");
  EXPECT_EQ(error_of(with("dt_s: \"0.1\"\n")),
            "t.yaml:3:7: dt_s: expected a number, got the quoted string \"0.1\"; allowed: a number in [1e-06, 1e+03]");
  EXPECT_EQ(error_of(with("max_steps: 1.5\n")),
            "t.yaml:3:12: max_steps: expected an integer, got '1.5'; allowed: an integer in [1, 10000000]");
  EXPECT_EQ(error_of(with("output: {dump_lattice: yes}\n")),
            "t.yaml:3:24: output.dump_lattice: expected true or false, got 'yes'; allowed: true, false");
  EXPECT_EQ(error_of(with("cost: 3\n")),
            "t.yaml:3:7: cost: expected a map, got '3'; allowed keys: connectivity, metric, w_distance, w_turn, w_clearance");
  EXPECT_EQ(error_of("lattice: {width: 8, height: 8}\nrobot: {start: [0, 0, 0], goal: [7, 7]}\n"),
            "t.yaml:2:16: robot.start: expected a cell [x, y], got a list of 3; write two integers, e.g. [3, 4] (x right, y up, (0, 0) bottom-left)");
}

TEST(ScenarioLoaderErrors, NonFiniteAndRanges) {
  EXPECT_EQ(error_of(with("dt_s: .nan\n")), "t.yaml:3:7: dt_s: got .nan (not a number); allowed: a number in [1e-06, 1e+03]");
  EXPECT_EQ(error_of(with("cost: {w_turn: -.inf}\n")), "t.yaml:3:16: cost.w_turn: got -.inf (infinite); allowed: a number in [0, 1e+30]");
  EXPECT_EQ(error_of(with("dt_s: 1e999\n")), "t.yaml:3:7: dt_s: got 1e999 (too large); allowed: a number in [1e-06, 1e+03]");
  EXPECT_EQ(error_of(with("dt_s: 0\n")), "t.yaml:3:7: dt_s: got 0; allowed: a number in [1e-06, 1e+03]");
  EXPECT_EQ(error_of(with("obstacles: [{id: a, type: crawler, crawler: {cells: [[1, 1]], move_probability: 1.5}}]\n")),
            "t.yaml:3:81: obstacles[0].crawler.move_probability: got 1.5; allowed: a number in [0, 1]");
  EXPECT_EQ(error_of(with("cost: {connectivity: 6}\n")), "t.yaml:3:22: cost.connectivity: got 6; allowed: 4 or 8");
  EXPECT_EQ(error_of("lattice: {width: 0, height: 8}\nrobot: {start: [0, 0], goal: [7, 7]}\n"),
            "t.yaml:1:18: lattice.width: got 0; allowed: an integer in [1, 16777216]");
  EXPECT_EQ(error_of("lattice: {width: 5000, height: 5000}\nrobot: {start: [0, 0], goal: [7, 7]}\n"),
            "t.yaml:1:10: lattice: 5000 x 5000 cells is too large; allowed: at most 16777216 cells (e.g. 4096 x 4096)");
  EXPECT_EQ(error_of(with("planner: {dmia: {danger_radius: 8, max_radius: 4}}\n")),
            "t.yaml:3:48: planner.dmia.max_radius: max_radius 4 is below danger_radius 8; allowed: max_radius >= danger_radius");
  const std::string splice_allowed = "; allowed: auto, or an integer from danger_radius (4) to 16777216";
  EXPECT_EQ(error_of(with("planner: {dmia: {danger_radius: 8, max_radius: 100, splice_radius: 4}}\n")),
            "t.yaml:3:68: planner.dmia.splice_radius: splice_radius 4 is below danger_radius 8; allowed: auto, or an "
            "integer from danger_radius (8) to 16777216");
  EXPECT_EQ(error_of(with("planner: {dmia: {splice_radius: wide}}\n")),
            "t.yaml:3:33: planner.dmia.splice_radius: expected auto or an integer, got 'wide'" + splice_allowed);
  EXPECT_EQ(error_of(with("planner: {dmia: {splice_radius: \"64\"}}\n")),
            "t.yaml:3:33: planner.dmia.splice_radius: expected auto or an integer, got the quoted string \"64\"" +
                splice_allowed);
  EXPECT_EQ(error_of(with("planner: {dmia: {splice_radius: [64]}}\n")),
            "t.yaml:3:33: planner.dmia.splice_radius: expected auto or an integer, got a list" + splice_allowed);
  EXPECT_EQ(error_of(with("planner: {dmia: {splice_radius: 3.5}}\n")),
            "t.yaml:3:33: planner.dmia.splice_radius: expected auto or an integer, got '3.5'" + splice_allowed);
  EXPECT_EQ(error_of(with("planner: {dmia: {splice_radius: 99999999999999999999}}\n")),
            "t.yaml:3:33: planner.dmia.splice_radius: got 99999999999999999999 (too large)" + splice_allowed);
  EXPECT_EQ(error_of(with("planner: {dmia: {splice_radius: 0}}\n")),
            "t.yaml:3:33: planner.dmia.splice_radius: splice_radius 0 is below danger_radius 4" + splice_allowed);
  const ScenarioSpec plus = load_scenario_text(with("planner: {dmia: {splice_radius: +90}}\n"), "t.yaml", "");
  EXPECT_EQ(dmia_of(plus.planner).splice_radius, 90);
  const ScenarioSpec quoted = load_scenario_text(with("planner: {dmia: {splice_radius: \"auto\"}}\n"), "t.yaml", "");
  EXPECT_EQ(dmia_of(quoted.planner).splice_radius, 0);
}

TEST(ScenarioLoaderErrors, EnumsAndPlanner) {
  EXPECT_EQ(error_of(with("planner: {algorithm: rrt}\n")),
            "t.yaml:3:22: planner.algorithm: unknown planner 'rrt'; allowed: astar, dstar-lite, dmia, dmia-repair, ais");
  EXPECT_EQ(error_of(with("planner: {algorithm: dstar}\n")),
            "t.yaml:3:22: planner.algorithm: unknown planner 'dstar'; did you mean dstar-lite? allowed: astar, dstar-lite, dmia, dmia-repair, ais");
  EXPECT_EQ(error_of(with("output: {frames: all}\n")),
            "t.yaml:3:18: output.frames: unknown frames mode 'all'; allowed: none, events, every");
  EXPECT_EQ(error_of(with("obstacles: [{id: a, type: flying, shape: {circle: 1}}]\n")),
            "t.yaml:3:27: obstacles[0].type: unknown type 'flying'; allowed: static, velocity, waypoints, dynamic, crawler");
}

TEST(ScenarioLoaderErrors, StartAndGoal) {
  EXPECT_EQ(error_of("lattice: {width: 8, height: 8}\nrobot: {start: [8, 0], goal: [7, 7]}\n"),
            "t.yaml:2:16: robot.start: cell (8, 0) is outside the 8 x 8 lattice; allowed: x in [0, 7], y in [0, 7]");
  EXPECT_EQ(error_of("map: {rows: ['.#', '..']}\nrobot: {start: [0, 0], goal: [1, 1]}\n"),
            "t.yaml:2:30: robot.goal: cell (1, 1) is blocked in the map; choose a free ('.') cell");
  EXPECT_EQ(error_of("lattice: {width: 8, height: 8}\nrobot: {start: [0, 0]}\n"),
            "t.yaml:2:8: robot.goal: missing required key; add goal: [x, y]");
}

TEST(ScenarioLoaderErrors, Maps) {
  EXPECT_EQ(error_of("map: {rows: ['...', '..']}\nrobot: {start: [0, 0], goal: [1, 1]}\n"),
            "t.yaml:1:21: map.rows[1]: row has 2 characters, the first row has 3; every row has the same length (one character per cell)");
  EXPECT_EQ(error_of("map: {rows: ['...', '.x.']}\nrobot: {start: [0, 0], goal: [1, 1]}\n"),
            "t.yaml:1:23: map.rows[1]: unknown map character 'x' at column 2; allowed: '.' free; '#', '@', 'O', 'T', 'W' blocked");
  EXPECT_EQ(error_of("map: {rows: ['..'], file: a.map}\nrobot: {start: [0, 0], goal: [1, 0]}\n"),
            "t.yaml:1:6: map: has both rows and file; give exactly one: rows: [...] (inline ASCII), file: <MovingAI .map>, "
            "ros: <map_server .yaml> or image: <PGM or PNG>");
  EXPECT_EQ(error_of("map: {}\nrobot: {start: [0, 0], goal: [1, 0]}\n"),
            "t.yaml:1:6: map: has none of rows, file, ros, image; give exactly one: rows: [...] (inline ASCII), file: "
            "<MovingAI .map>, ros: <map_server .yaml> or image: <PGM or PNG>");
  EXPECT_EQ(error_of("map: {file: no/such.map}\nrobot: {start: [0, 0], goal: [1, 0]}\n"),
            "t.yaml:1:13: map.file: file not found: no/such.map; relative paths start at the scenario file's folder");
  EXPECT_EQ(error_of("lattice: {width: 3}\nmap: {rows: ['..']}\nrobot: {start: [0, 0], goal: [1, 0]}\n"),
            "t.yaml:1:18: lattice.width: got 3 but the map is 2 cells wide; remove it (it defaults to the map's) or write 2");
  EXPECT_EQ(error_of("lattice: {height: 3}\nrobot: {start: [0, 0], goal: [1, 0]}\n"),
            "t.yaml:1:10: lattice.width: missing required key; add lattice: {width: <cells>} or a map");
}

TEST(ScenarioLoaderErrors, Obstacles) {
  EXPECT_EQ(error_of(with("obstacles:\n  - {id: a, shape: {circle: 1}}\n  - {id: a, shape: {circle: 1}}\n")),
            "t.yaml:5:10: obstacles[1].id: duplicate id 'a' (also obstacles[0]); give every obstacle its own id");
  EXPECT_EQ(error_of(with("obstacles: [{shape: {circle: 1}}]\n")),
            "t.yaml:3:13: obstacles[0].id: missing required key; add id: <a name>");
  EXPECT_EQ(error_of(with("obstacles: [{id: a, shape: {box: [1, -2]}}]\n")),
            "t.yaml:3:38: obstacles[0].shape.box[1]: got -2; allowed: a number in [0.001, 1e+07]");
  EXPECT_EQ(error_of(with("obstacles: [{id: a, shape: {box: [1, 1], circle: 1}}]\n")),
            "t.yaml:3:28: obstacles[0].shape: more than one shape given (box, circle); give exactly one of polygon, box, circle");
  EXPECT_EQ(error_of(with("obstacles: [{id: a, shape: {polygon: [[0, 0], [1, 0]]}}]\n")),
            "t.yaml:3:38: obstacles[0].shape.polygon: has 2 entries; allowed: 3 to 1024 vertices");
  EXPECT_EQ(error_of(with("obstacles: [{id: a, type: crawler, crawler: {cells: [[1, 1], [2, 2]]}}]\n")),
            "t.yaml:3:62: obstacles[0].crawler.cells[1]: cell (2, 2) does not share a side with (1, 1); a crawler is a 4-connected chain, head first");
  EXPECT_EQ(error_of(with("obstacles: [{id: a, type: crawler, crawler: {cells: [[1, 1], [1, 2], [1, 1]]}}]\n")),
            "t.yaml:3:70: obstacles[0].crawler.cells[2]: cell (1, 1) repeats obstacles[0].crawler.cells[0]; a crawler visits each cell once");
  EXPECT_EQ(error_of(with("obstacles: [{id: a, shape: {circle: 1}, schedule: [{action: appear}]}]\n")),
            "t.yaml:3:52: obstacles[0].schedule[0]: has neither at_step nor at_s; give exactly one: at_step: <step> or at_s: <seconds>");
  EXPECT_EQ(error_of(with("obstacles: [{id: a, shape: {circle: 1}, schedule: [{at_step: 1, action: appear, pose: {}}]}]\n")),
            "t.yaml:3:81: obstacles[0].schedule[0].pose: only a jump takes a pose; remove it or write action: jump");
}

TEST(ScenarioLoaderErrors, AliasesAreRefused) {
  EXPECT_EQ(error_of(with("a: &x 1\nseed: *x\n")),
            "t.yaml:4:7: YAML aliases (*name) are not supported; write the value out in full");
}

TEST(ScenarioLoaderErrors, BinaryAndFiles) {
  EXPECT_EQ(error_of(std::string("seed: 1\nab\0c\n", 13)), "t.yaml:2:3: control byte 0x00 in the file; a scenario is a UTF-8 text file");
  EXPECT_EQ(error_of("seed: \xff\n"), "t.yaml:1:7: invalid UTF-8 byte sequence; a scenario is a UTF-8 text file");
  try {
    load_scenario_file("/no/such/dir/x.yaml");
    FAIL() << "loaded a missing file";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/no/such/dir/x.yaml: cannot open the scenario: file not found; check the path");
  }
}

TEST(ScenarioLoader, LoadsFromFileWithRelativeMap) {
  const fs::path dir = fs::temp_directory_path() / "dmiasim_loader_test";
  fs::create_directories(dir / "maps");
  {
    std::ofstream(dir / "maps" / "tiny.map") << "type octile\nheight 2\nwidth 3\nmap\n..@\n...\n";
    std::ofstream(dir / "s.yaml") << "map: {file: maps/tiny.map}\nrobot: {start: [0, 0], goal: [1, 1]}\n";
  }
  const ScenarioSpec s = load_scenario_file((dir / "s.yaml").string());
  EXPECT_EQ(s.map.format, "movingai");
  EXPECT_EQ(s.map.file, "maps/tiny.map");
  EXPECT_EQ(s.map.file_resolved, (dir / "maps" / "tiny.map").lexically_normal().string());
  EXPECT_EQ(s.width, 3);
  EXPECT_EQ(s.height, 2);
  // MovingAI's first row is the top: '@' at file (2, 0) is lattice (2, 1).
  EXPECT_EQ(s.map.blocked, (std::vector<std::uint8_t>{0, 0, 0, 0, 0, 1}));
  EXPECT_EQ(s.name, "s");
  const nlohmann::json j = spec_to_json(s);
  EXPECT_EQ(j["map"], (nlohmann::json{{"file", "maps/tiny.map"}}));
  EXPECT_EQ(spec_to_json(load_scenario_text(j.dump(), (dir / "s.yaml").string(), dir.string())), j);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dmiasim

namespace dmiasim {
namespace {

// Specs built in code (sim/scenes.h) leave robot speed and radius at 0 and may carry only the
// blocked array: spec_to_json still writes a file that loads.
TEST(ScenarioLoader, SpecToJsonOfACodeBuiltSpec) {
  ScenarioSpec s;
  s.name = "coded";
  s.width = 3;
  s.height = 2;
  s.map.blocked = {0, 1, 0, 0, 0, 0};  // (1, 0) blocked
  s.robot.start = {0, 0};
  s.robot.goal = {2, 1};
  const nlohmann::json j = spec_to_json(s);
  EXPECT_EQ(j["map"]["rows"], nlohmann::json::array({"...", ".#."}));
  EXPECT_EQ(j["robot"]["speed_mps"], 10.0);
  const ScenarioSpec back = load_scenario_text(j.dump(), "coded.yaml", "");
  EXPECT_EQ(back.map.blocked, s.map.blocked);
  EXPECT_DOUBLE_EQ(back.robot.radius_m, 0.3);
}

}  // namespace
}  // namespace dmiasim

namespace dmiasim {
namespace {

TEST(ScenarioLoaderErrors, Suggestions) {
  EXPECT_EQ(error_of(with("Seed: 1\n")), "t.yaml:3:1: Seed: unknown key; did you mean seed?");
  EXPECT_EQ(error_of(with("planner: {algorithm: dmai}\n")),
            "t.yaml:3:22: planner.algorithm: unknown planner 'dmai'; did you mean dmia? allowed: astar, dstar-lite, dmia, dmia-repair, ais");
  EXPECT_EQ(error_of(with("obstacles: [{id: a, shap: {circle: 1}}]\n")),
            "t.yaml:3:21: obstacles[0].shap: unknown key; did you mean shape?");
  // Nothing close: list what is allowed instead of a poor guess.
  EXPECT_EQ(error_of(with("obstacles: [{id: a, x: 1}]\n")),
            "t.yaml:3:21: obstacles[0].x: unknown key; allowed keys: id, type, shape, pose, velocity_mps, "
            "angular_velocity_dps, waypoints, dynamic, crawler, present, schedule");
}

}  // namespace
}  // namespace dmiasim

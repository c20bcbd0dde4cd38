// The route a new obstacle kind takes: an `orbit` kind registered from this file alone (a box that
// circles a centre) goes through the loader (its keys, their errors), the effective scenario, the
// model, the physics world, the lattice cells the loop rasterises and the frame's scene.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "model/model.h"
#include "physics/world.h"
#include "planner/factory.h"
#include "render/scene/scene.h"
#include "scenario/loader.h"
#include "scenario/obstacle_kind.h"
#include "sim/simulation.h"

namespace dmiasim {
namespace {

struct OrbitParams : KindParams {
  Vec2 centre_m = Vec2::Zero();
  double period_s = 1.0;
  bool clockwise = false;
};

const OrbitParams& orbit_of(const ObstacleSpec& o) { return static_cast<const OrbitParams&>(*o.params); }

constexpr std::array<std::uint8_t, 4> kOrbitColour = {0, 160, 90, 255};

ObstacleKind orbit_kind() {
  ObstacleKind k;
  k.name = "orbit";
  k.body = BodyModel::Kinematic;
  k.keys = {"shape", "pose", "orbit"};
  k.read = [](const KindKeys& f, ObstacleSpec& o) {
    const std::string hint = "{centre_m: [x, y], period_s: 4}";
    f.require("orbit", hint);
    const auto m = f.map("orbit", {"centre_m", "period_s", "clockwise"}, hint);
    auto p = std::make_shared<OrbitParams>();
    p->centre_m = m->vec2("centre_m", key_range::position_m());
    if (m->has("period_s")) p->period_s = m->number("period_s", KeyRange{0.0, 1e6, true, false});
    if (m->has("clockwise")) p->clockwise = m->flag("clockwise");
    o.params = std::move(p);
  };
  k.write = [](const ObstacleSpec& o, nlohmann::json& out) {
    const OrbitParams& p = orbit_of(o);
    out["orbit"] = {
        {"centre_m", {p.centre_m.x(), p.centre_m.y()}}, {"period_s", p.period_s}, {"clockwise", p.clockwise}};
  };
  // The body's origin circles the centre (counter-clockwise unless asked); the body keeps its angle.
  k.law = [](const ObstacleSpec& o, const KinematicAnchor& a, long step, double dt_s) {
    const OrbitParams& p = orbit_of(o);
    const double turn_rad =
        (p.clockwise ? -2 : 2) * std::numbers::pi * static_cast<double>(step - a.step) * dt_s / p.period_s;
    const Vec2 r = a.position_m - p.centre_m;
    const double c = std::cos(turn_rad), s = std::sin(turn_rad);
    return KinematicPose{p.centre_m + Vec2(c * r.x() - s * r.y(), s * r.x() + c * r.y()), a.angle_rad};
  };
  k.colour = kOrbitColour;
  return k;
}

MotionKind orbit() {
  static const MotionKind kind = register_obstacle_kind(orbit_kind());
  return kind;
}

std::string scenario(const std::string& orbit_obstacle) {
  return R"(name: orbit
seed: 3
lattice: {width: 20, height: 20, cell_m: 1.0}
dt_s: 0.1
max_steps: 50
robot: {start: [1, 1], goal: [18, 1]}
planner: {algorithm: astar}
obstacles:
)" + orbit_obstacle;
}

const std::string kOrbiter = R"(  - id: moon
    type: orbit
    shape: {box: [1, 1]}
    pose: {position_m: [10.5, 14.5]}
    orbit: {centre_m: [10.5, 10.5], period_s: 4}
)";

std::string error_of(const std::string& yaml) {
  try {
    load_scenario_text(yaml, "orbit.yaml", "");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(loaded)";
}

int cell_index(int x, int y) { return y * 20 + x; }

TEST(ObstacleKind, BuiltInKindsKeepTheirIndices) {
  const std::vector<std::string> names = obstacle_kind_names();
  ASSERT_GE(names.size(), 5u);
  EXPECT_EQ(obstacle_kind(MotionKind::Static).name, "static");
  EXPECT_EQ(obstacle_kind(MotionKind::Velocity).name, "velocity");
  EXPECT_EQ(obstacle_kind(MotionKind::Waypoints).name, "waypoints");
  EXPECT_EQ(obstacle_kind(MotionKind::Dynamic).name, "dynamic");
  EXPECT_EQ(obstacle_kind(MotionKind::Crawler).name, "crawler");
  EXPECT_EQ(obstacle_kind(MotionKind::Crawler).body, BodyModel::Cells);
  MotionKind found;
  ASSERT_NE(find_obstacle_kind("waypoints", &found), nullptr);
  EXPECT_EQ(found, MotionKind::Waypoints);
  EXPECT_EQ(find_obstacle_kind("orbit-not-registered"), nullptr);
}

TEST(ObstacleKind, RegistrationRejectsClashesAndMissingHooks) {
  (void)orbit();
  EXPECT_THROW(register_obstacle_kind(orbit_kind()), std::invalid_argument);  // the name is taken
  ObstacleKind no_law;
  no_law.name = "no-law";
  no_law.body = BodyModel::Kinematic;
  EXPECT_THROW(register_obstacle_kind(no_law), std::invalid_argument);
  ObstacleKind clash;
  clash.name = "clash";
  clash.keys = {"schedule"};
  EXPECT_THROW(register_obstacle_kind(clash), std::invalid_argument);
  EXPECT_EQ(find_obstacle_kind("no-law"), nullptr);
  EXPECT_EQ(find_obstacle_kind("clash"), nullptr);
}

TEST(ObstacleKind, RegisteredKindIsReadAndEchoed) {
  const MotionKind kind = orbit();
  const ScenarioSpec s = load_scenario_text(scenario(kOrbiter), "orbit.yaml", "");
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].motion, kind);
  EXPECT_DOUBLE_EQ(orbit_of(s.obstacles[0]).period_s, 4.0);
  EXPECT_EQ(orbit_of(s.obstacles[0]).centre_m, Vec2(10.5, 10.5));
  const nlohmann::json j = spec_to_json(s);
  EXPECT_EQ(j["obstacles"][0]["type"], "orbit");
  EXPECT_EQ(j["obstacles"][0]["orbit"]["period_s"], 4.0);
  EXPECT_EQ(j["obstacles"][0]["orbit"]["clockwise"], false);
  EXPECT_EQ(j["obstacles"][0]["pose"]["position_m"][1], 14.5);
}

TEST(ObstacleKind, RegisteredKindKeysFailWithFileLineColumn) {
  (void)orbit();
  std::string bad = kOrbiter;
  bad.replace(bad.find("period_s: 4"), 11, "period_s: -1");
  EXPECT_EQ(error_of(scenario(bad)),
            "orbit.yaml:13:47: obstacles[0].orbit.period_s: got -1; allowed: a number in (0, 1e+06]");
  std::string unknown = kOrbiter;
  unknown.replace(unknown.find("period_s: 4"), 11, "periods: 4");
  EXPECT_EQ(error_of(scenario(unknown)),
            "orbit.yaml:13:37: obstacles[0].orbit.periods: unknown key; did you mean period_s?");
  std::string missing = kOrbiter;
  missing.erase(missing.find("    orbit:"));
  EXPECT_EQ(error_of(scenario(missing)),
            "orbit.yaml:9:5: obstacles[0].orbit: missing required key; add orbit: {centre_m: [x, y], period_s: 4}");
  std::string not_flag = kOrbiter;
  not_flag.replace(not_flag.find("period_s: 4"), 11, "clockwise: 3");
  EXPECT_EQ(error_of(scenario(not_flag)).rfind("orbit.yaml:13:48: obstacles[0].orbit.clockwise: ", 0), 0u)
      << error_of(scenario(not_flag));
  // Another kind's key, and this kind's key on another kind, are mistakes.
  EXPECT_EQ(error_of(scenario(kOrbiter + "    velocity_mps: [1, 0]\n")),
            "orbit.yaml:14:5: obstacles[0].velocity_mps: not used by an obstacle of type orbit; allowed for orbit: "
            "id, type, present, schedule, shape, pose, orbit");
  std::string on_static = kOrbiter;
  on_static.replace(on_static.find("type: orbit"), 11, "type: static");
  EXPECT_EQ(error_of(scenario(on_static)),
            "orbit.yaml:13:5: obstacles[0].orbit: not used by an obstacle of type static; allowed for static: "
            "id, type, present, schedule, shape, pose");
  // The type list names the registered kind too.
  std::string typo = kOrbiter;
  typo.replace(typo.find("type: orbit"), 11, "type: orbitt");
  EXPECT_NE(error_of(scenario(typo)).find("did you mean orbit?"), std::string::npos) << error_of(scenario(typo));
}

TEST(ObstacleKind, RegisteredKindMovesRasterisesAndIsDrawn) {
  const MotionKind kind = orbit();
  const Model model = compile(load_scenario_text(scenario(kOrbiter), "orbit.yaml", ""));
  ASSERT_EQ(model.obstacles.size(), 1u);
  EXPECT_FALSE(model.obstacles[0].fixed);
  ASSERT_EQ(model.obstacles[0].pieces_m.size(), 1u);  // the box, as one convex piece

  // Physics: a quarter period (1 s, 10 steps) turns the origin from above the centre to its left.
  PhysicsWorld world(model);
  std::vector<int> cells;
  world.cells(0, cells);
  EXPECT_EQ(cells, std::vector<int>{cell_index(10, 14)});
  for (long k = 1; k <= 10; ++k) world.step(k, Vec2(1.5, 1.5));
  EXPECT_NEAR(world.body(0).position_m.x(), 6.5, 1e-12);
  EXPECT_NEAR(world.body(0).position_m.y(), 10.5, 1e-12);
  EXPECT_TRUE(world.body(0).moved);
  cells.clear();
  world.cells(0, cells);
  EXPECT_EQ(cells, std::vector<int>{cell_index(6, 10)});
  // Clockwise, the same quarter period ends right of the centre.
  std::string cw = kOrbiter;
  cw.replace(cw.find("period_s: 4"), 11, "period_s: 4, clockwise: true");
  const Model cw_model = compile(load_scenario_text(scenario(cw), "orbit.yaml", ""));
  PhysicsWorld cw_world(cw_model);
  for (long k = 1; k <= 10; ++k) cw_world.step(k, Vec2(1.5, 1.5));
  EXPECT_NEAR(cw_world.body(0).position_m.x(), 14.5, 1e-12);
  cells.clear();
  cw_world.cells(0, cells);
  EXPECT_EQ(cells, std::vector<int>{cell_index(14, 10)});

  // The loop: the same cells in its lattice, and a snapshot the frames draw in the kind's colour.
  Simulation sim(model, make_scenario_planner(model));
  sim.start();
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(sim.step());
  ASSERT_EQ(sim.state().body_cells.size(), 1u);
  EXPECT_EQ(sim.state().body_cells[0], std::vector<int>{cell_index(6, 10)});
  const Snapshot snap = sim.snapshot();
  ASSERT_EQ(snap.bodies.size(), 1u);
  EXPECT_EQ(snap.bodies[0].motion, kind);
  ASSERT_EQ(snap.bodies[0].outline.polygons_m.size(), 1u);
  const Rgba own{kOrbitColour[0], kOrbitColour[1], kOrbitColour[2], kOrbitColour[3]};
  const Palette pal;
  EXPECT_EQ(body_colour(pal, kind), own);
  const Scene scene = build_scene(model, snap, FrameSize{200, 200});
  int drawn = 0;
  for (const Shape& shape : scene.shapes)
    if (shape.layer == Layer::Bodies && shape.colour == own) ++drawn;
  EXPECT_EQ(drawn, 1);  // its outline; the fill is the same hue at the palette's fill alpha
}

}  // namespace
}  // namespace dmiasim

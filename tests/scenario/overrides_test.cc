// `key.path=value` overrides: applied before validation, checked like the file's own keys,
// and reported against `--set` when they are wrong.
#include <gtest/gtest.h>

#include <string>

#include "../planner/clonal/spec_params.h"
#include "planner/factory.h"
#include "scenario/loader.h"

namespace dmiasim {
namespace {

const char* const kBase = R"(lattice: {width: 10, height: 10}
robot: {start: [0, 0], goal: [9, 9]}
planner: {algorithm: dmia, dmia: {danger_radius: 4}}
obstacles:
  - {id: a, shape: {circle: 1}}
  - {id: b, shape: {circle: 1}}
  - {id: w, type: crawler, crawler: {cells: [[5, 5], [5, 6]]}}
expect:
)";

ScenarioSpec load(const Overrides& o) { return load_scenario_text(kBase, "s.yaml", "", o); }

std::string error_of(const Overrides& o) {
  try {
    load(o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(loaded)";
}

std::string load_error(const char* text, const Overrides& o) {
  try {
    load_scenario_text(text, "s.yaml", "", o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(loaded)";
}

TEST(ScenarioOverrides, SetScalarsListsAndNames) {
  const ScenarioSpec s = load({{"planner.dmia.danger_radius", "8"},
                               {"seed", "3"},
                               {"planner.algorithm", "ais"},
                               {"robot.goal", "[5,6]"},
                               {"obstacles[2].crawler.move_probability", "0.75"},
                               {"obstacles[1].shape", "{box: [2, 4]}"},
                               {"max_steps", "77"}});
  EXPECT_EQ(dmia_of(s.planner).danger_radius, 8);
  EXPECT_EQ(s.seed, 3u);
  EXPECT_EQ(s.planner.algorithm, "ais");
  EXPECT_EQ(s.robot.goal, (Cell{5, 6}));
  EXPECT_EQ(s.obstacles[2].crawler.move_probability, 0.75);
  EXPECT_EQ(s.obstacles[1].shape.kind, ShapeKind::Box);
  EXPECT_EQ(s.obstacles[1].shape.half_height_m, 2.0);
  EXPECT_EQ(s.max_steps, 77);
  // Untouched keys keep the file's values and positions.
  EXPECT_EQ(s.obstacles[0].loc.line, 5);
}

TEST(ScenarioOverrides, CreatesMissingSections) {
  const ScenarioSpec s = load({{"output.frames", "none"}, {"expect.outcome", "reached"}, {"cost.connectivity", "4"}});
  EXPECT_EQ(s.output.frames, FramesMode::None);
  EXPECT_EQ(s.expect.outcome, "reached");
  EXPECT_EQ(s.cost.connectivity, Connectivity::Four);
}

TEST(ScenarioOverrides, LaterOverridesWin) {
  EXPECT_EQ(load({{"seed", "3"}, {"seed", "4"}}).seed, 4u);
}

TEST(ScenarioOverrides, ErrorsNameTheCommandLine) {
  EXPECT_EQ(error_of({{"planner.dmia.danger_radus", "8"}}),
            "--set: planner.dmia.danger_radus: unknown key; did you mean danger_radius?");
  EXPECT_EQ(error_of({{"plannr.algorithm", "ais"}}), "--set: plannr: unknown key; did you mean planner?");
  EXPECT_EQ(error_of({{"planner.algorithm", "rrt"}}),
            "--set: planner.algorithm: unknown planner 'rrt'; allowed: astar, dstar-lite, dmia, dmia-repair, ais");
  EXPECT_EQ(error_of({{"robot.goal", "[5, x]"}}),
            "--set: robot.goal[1]: expected an integer, got 'x'; allowed: an integer cell coordinate");
  EXPECT_EQ(error_of({{"robot.goal", "[10, 0]"}}),
            "--set: robot.goal: cell (10, 0) is outside the 10 x 10 lattice; allowed: x in [0, 9], y in [0, 9]");
  EXPECT_EQ(error_of({{"obstacles[5].id", "x"}}), "--set: obstacles[5]: index 5 is out of range; the list has 3 entries");
  EXPECT_EQ(error_of({{"planner.dmia.clones[0]", "1"}}),
            "--set: planner.dmia.clones: no such list in the scenario; an index needs a list that exists");
  EXPECT_EQ(error_of({{"robot..goal", "1"}}),
            "--set: robot..goal: bad key path; write keys separated by dots and list entries as [index], e.g. "
            "obstacles[2].crawler.move_probability");
  EXPECT_EQ(error_of({{"seed", "[1"}}),
            "--set: seed: cannot parse the value as YAML: end of sequence flow not found; write a number, a name or a "
            "flow list such as [5, 6]");
  EXPECT_EQ(error_of({{"dt_s", ".nan"}}), "--set: dt_s: got .nan (not a number); allowed: a number in [1e-06, 1e+03]");
  EXPECT_EQ(error_of({{"expect.bogus", "1"}}), "--set: expect.bogus: unknown key; allowed keys: outcome, collisions_max, "
                                               "replans_min, replans_max, f_max, steps_max, fallbacks_max, "
                                               "infeasible_max, danger_replans_min");
}

TEST(ScenarioOverrides, AnOverrideThatClashesWithTheFilesShapePointsAtTheFile) {
  // The file wrote robot.start as a list: a key inside it cannot be set. The file's node is
  // where the shape was chosen, so the error points there and names the override by its key
  // (it may come from a flag such as --frames, not only from --set).
  EXPECT_EQ(error_of({{"robot.start.x", "1"}}),
            "s.yaml:2:16: robot.start: robot.start is a list, not a map, so the override of robot.start.x cannot "
            "set a key inside it; write robot.start as a map in the file, or leave that override out");
  EXPECT_EQ(error_of({{"lattice[0]", "1"}}),
            "s.yaml:1:10: lattice: lattice is a map, not a list, so the override of lattice[0] cannot index into "
            "it; write lattice as a list in the file, or leave that override out");
  EXPECT_EQ(load_error("lattice: {width: 10, height: 10}\nrobot: {start: [0, 0], goal: [9, 9]}\noutput: [1, 2]\n",
                       {{"output.frames", "none"}}),
            "s.yaml:3:9: output: output is a list, not a map, so the override of output.frames cannot set a key "
            "inside it; write output as a map in the file, or leave that override out");
  // A clash with a node the overrides made themselves is still the command line's.
  EXPECT_EQ(error_of({{"seed", "[1, 2]"}, {"seed.x", "1"}}),
            "--set: seed.x: seed is a list, not a map; set keys only inside maps");
}

TEST(ScenarioOverrides, FileErrorsStillPointAtTheFile) {
  // An override elsewhere does not hide a real error in the file.
  try {
    load_scenario_text("lattice: {width: 4, height: 4}\nrobot: {start: [0, 0], goal: [9, 9]}\n", "f.yaml", "",
                       {{"seed", "2"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.loc().file, "f.yaml");
    EXPECT_EQ(e.loc().line, 2);
    EXPECT_EQ(e.key_path(), "robot.goal");
  }
}

}  // namespace
}  // namespace dmiasim

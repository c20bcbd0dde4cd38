// Every scenario in scenarios/ compiles and runs 300 physics steps with the bodies' invariants
// intact: this ties the model and physics to the files people actually write.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "model/model.h"
#include "physics/world.h"
#include "planner/factory.h"
#include "scenario/loader.h"

namespace dmiasim {
namespace {

std::vector<std::string> scenario_files() {
  std::vector<std::string> out;
  const std::filesystem::path root = std::filesystem::path(DMIASIM_SOURCE_DIR) / "scenarios";
  if (!std::filesystem::exists(root)) return out;
  // scenarios/maps/ holds map files (ROS map_server YAMLs among them), not scenarios.
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (!e.is_regular_file() || e.path().extension() != ".yaml") continue;
    if (e.path().parent_path().filename() == "maps") continue;
    out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(PhysicsScenarios, EveryScenarioRunsWithIntactBodies) {
  const auto files = scenario_files();
  if (files.empty()) GTEST_SKIP() << "no scenarios/ folder";
  int ran = 0;
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    ScenarioSpec spec;
    try {
      spec = load_scenario_file(file);
    } catch (const InputError& e) {
      // Every shipped scenario must load; the loader's own tests say why one does not.
      ADD_FAILURE() << "does not load: " << e.what();
      continue;
    }
    const Model m = compile(spec);
    PhysicsWorld w(m);
    const Vec2 robot_m((m.spec.robot.start.x + 0.5) * m.cell_m, (m.spec.robot.start.y + 0.5) * m.cell_m);
    std::vector<int> cells;
    for (long k = 1; k <= 300; ++k) {
      w.step(k, robot_m);
      for (int i = 0; i < w.body_count(); ++i) {
        const BodyState& b = w.body(i);
        cells.clear();
        w.cells(i, cells);
        for (int c : cells) ASSERT_TRUE(c >= 0 && c < m.width * m.height);
        if (!b.present) {
          ASSERT_TRUE(cells.empty());
        }
        const MotionKind motion = m.spec.obstacles[i].motion;
        if (motion == MotionKind::Crawler && b.present) {
          std::set<Cell> seen;
          for (std::size_t j = 0; j < b.crawler_cells.size(); ++j) {
            const Cell c = b.crawler_cells[j];
            ASSERT_TRUE(c.x >= 0 && c.y >= 0 && c.x < m.width && c.y < m.height);
            ASSERT_EQ(m.static_blocked[c.y * m.width + c.x], 0);
            ASSERT_TRUE(seen.insert(c).second);
            if (j > 0) {
              ASSERT_EQ(std::abs(c.x - b.crawler_cells[j - 1].x) + std::abs(c.y - b.crawler_cells[j - 1].y),
                        1);
            }
          }
        }
        if (motion == MotionKind::Dynamic && b.present) {
          ASSERT_GT(b.position_m.x(), -0.05);
          ASSERT_GT(b.position_m.y(), -0.05);
          ASSERT_LT(b.position_m.x(), m.width * m.cell_m + 0.05);
          ASSERT_LT(b.position_m.y(), m.height * m.cell_m + 0.05);
        }
      }
    }
    ++ran;
  }
  EXPECT_GT(ran, 0);
}

// A crawler's pace given per second (crawler.moves_per_s) keeps its speed when dt_s
// changes; the per-step move_probability does not. Squares crawled over 200 s, in one open room.
double squares_per_s(const std::string& pace, double dt_s) {
  const std::string text = "dt_s: " + std::to_string(dt_s) +
                           "\nlattice: {width: 60, height: 60}\nobstacles:\n"
                           "  - {id: worm, type: crawler, crawler: {cells: [[30, 30], [30, 31], [30, 32]], " +
                           pace + "}}\nrobot: {start: [0, 0], goal: [59, 59]}\n";
  const Model m = compile(load_scenario_text(text, "pace.yaml", "."));
  PhysicsWorld w(m);
  const long steps = static_cast<long>(std::lround(200.0 / dt_s));
  long moves = 0;
  for (long k = 1; k <= steps; ++k) {
    const Cell head = w.body(0).crawler_cells.front();
    w.step(k, Vec2(0.5, 0.5));
    if (w.body(0).crawler_cells.front() != head) ++moves;
  }
  return static_cast<double>(moves) / 200.0;
}

TEST(PhysicsScenarios, CrawlerPacePerSecondDoesNotDependOnDt) {
  // 2 squares per second: 400 expected moves in 200 s whatever the step (binomial sd < 20).
  const double coarse = squares_per_s("moves_per_s: 2", 0.1);
  const double fine = squares_per_s("moves_per_s: 2", 0.025);
  EXPECT_NEAR(coarse, 2.0, 0.3);
  EXPECT_NEAR(fine, 2.0, 0.3);
  // The same per-step probability crawls four times as fast at a step four times shorter.
  EXPECT_NEAR(squares_per_s("move_probability: 0.2", 0.025) / squares_per_s("move_probability: 0.2", 0.1), 4.0, 0.8);
}

}  // namespace
}  // namespace dmiasim

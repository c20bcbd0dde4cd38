// The loop's deferred rasterisation (sim/simulation.h, "Deferred rasterisation") against
// rasterising everything afresh. In random scenes crowded with bouncing discs and boxes, a
// turning polygon and a crawler, after every step the lattice as the loop keeps it (deferred
// bodies still on their old cells) must agree with a fresh rasterisation on every cell the loop
// reads before its next plan, and every reader of the whole lattice (state(), snapshot(), a
// planner's request, the observers) must see the fresh lattice in full.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "model/model.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "sim/simulation.h"

namespace dmiasim {

/// Reads what the loop keeps without finishing it (Simulation befriends this for tests).
struct SimulationInternals {
  static const SimState& kept(const Simulation& sim) { return sim.state_; }
  static int deferred(const Simulation& sim) { return sim.dirty_count_; }
};

namespace {

struct Scene {
  std::string yaml;
  double radius_m = 0.0;
};

// A random scene: `bodies` bouncing discs and boxes on a 36 x 26 lattice with a few
// static blocks, a turning L-shaped polygon, a crawler, and a robot of a random footprint that
// drives corner to corner (fast enough to enter cells and replan round the traffic).
Scene random_scene(unsigned seed, int bodies, double sensor_range_m) {
  std::mt19937 rng(seed);
  auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const int w = 36, h = 26;
  std::ostringstream y;
  y << "name: lazy-" << seed << "\nseed: " << seed << "\ndt_s: 0.05\nmax_steps: 500\nmap:\n  rows:\n";
  for (int r = 0; r < h; ++r) {
    std::string row(static_cast<std::size_t>(w), '.');
    if (r == 8 || r == 17) {
      for (int x = 10; x < 13; ++x) row[static_cast<std::size_t>(x)] = '#';
      for (int x = 23; x < 25; ++x) row[static_cast<std::size_t>(x)] = '#';
    }
    y << "    - \"" << row << "\"\n";
  }
  y << "obstacles:\n";
  for (int i = 0; i < bodies; ++i) {
    // On a coarse grid so that they start apart.
    const double px = 3.0 + (i % 8) * 4.2 + uni(-0.4, 0.4), py = 3.5 + (i / 8 % 5) * 4.6 + uni(-0.4, 0.4);
    y << "  - {id: b" << i << ", type: dynamic, shape: ";
    if (i % 3 == 0) {
      y << "{box: [" << uni(0.4, 2.2) << ", " << uni(0.3, 1.2) << "]}";
    } else {
      y << "{circle: " << uni(0.25, 1.1) << "}";
    }
    y << ", pose: {position_m: [" << px << ", " << py << "], angle_deg: " << uni(0, 90) << "}, dynamic: {velocity_mps: ["
      << uni(-3.5, 3.5) << ", " << uni(-3.5, 3.5) << "], angular_velocity_dps: " << uni(-90, 90) << "}}\n";
  }
  y << "  - {id: ell, type: velocity, shape: {polygon: [[-1.5, -1.5], [1.5, -1.5], [1.5, -0.4], [-0.4, -0.4], [-0.4, 1.5], "
       "[-1.5, 1.5]]}, pose: {position_m: [18.0, 12.5]}, velocity_mps: [0.4, -0.2], angular_velocity_dps: 40}\n";
  y << "  - {id: worm, type: crawler, crawler: {cells: [[30, 20], [30, 21], [31, 21]], move_probability: 0.7}}\n";
  const double radii[] = {0.3, 0.45, 0.7, 0.9};
  Scene s;
  s.radius_m = radii[seed % 4];
  y << "robot: {start: [1, 1], goal: [" << w - 2 << ", " << h - 2 << "], speed_mps: 1.5, radius_m: " << s.radius_m;
  if (sensor_range_m > 0.0) y << ", sensor_range_m: " << sensor_range_m;
  y << "}\nplanner: {algorithm: astar}\n";
  s.yaml = y.str();
  return s;
}

// The lattice rasterised from scratch: the static map and every moving body's cells now.
Lattice fresh_lattice(const Model& m, const Simulation& sim) {
  Lattice fresh(m.width, m.height, m.cell_m);
  for (int c = 0; c < fresh.size(); ++c) {
    if (m.static_blocked[static_cast<std::size_t>(c)] != 0) fresh.set_static(fresh.cell(c), true);
  }
  fresh.set_footprint(m.spec.robot.radius_m);
  std::vector<Cell> dynamic;
  std::vector<int> cells;
  for (int i = 0; i < sim.world().body_count(); ++i) {
    if (m.obstacles[static_cast<std::size_t>(i)].fixed) continue;
    cells.clear();
    sim.world().cells(i, cells);
    for (const int c : cells) dynamic.push_back(fresh.cell(c));
  }
  fresh.set_dynamic_cells(dynamic);
  return fresh;
}

// Every cell the loop reads from the end of this step to its next plan: the remaining memory
// cell, the robot's cell and the cell ahead, the last two executed cells, and the 8 neighbours of
// each (the clearance term of an entered cell).
std::vector<Cell> read_cells(const SimState& s) {
  std::vector<Cell> centres;
  for (std::size_t i = s.path_index; i < s.memory.size(); ++i) centres.push_back(s.memory[i]);
  centres.push_back(s.robot_cell);
  centres.push_back(s.heading);
  centres.push_back(s.last_entered);
  centres.push_back(s.before_last_entered);
  std::vector<Cell> out;
  for (const Cell c : centres) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) out.push_back(Cell{c.x + dx, c.y + dy});
    }
  }
  return out;
}

// Checks after every step; at random steps also the full lattice through each reader.
class Checker : public SimObserver {
 public:
  Checker(const Model& m, unsigned seed) : m_(m), rng_(seed) {}
  void on_event(const Simulation& sim, const PlanEvent&) override {
    // An observer of an event reads the lattice the planner saw (the lattice dump does).
    full(sim, sim.state().lattice, "event");
  }
  void on_step(const Simulation& sim) override {
    const SimState& kept = SimulationInternals::kept(sim);
    const int deferred = SimulationInternals::deferred(sim);
    if (deferred > 0) ++deferred_steps;
    const Lattice fresh = fresh_lattice(m_, sim);
    for (const Cell c : read_cells(kept)) {
      if (!fresh.inside(c)) continue;
      if (kept.lattice.occupied(c) != fresh.occupied(c)) {
        ++stale_reads;
        if (first_stale.empty()) {
          first_stale = "step " + std::to_string(kept.step) + " cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
        }
      }
    }
    // Anything deferred is out of date somewhere off the watched cells (else the test is idle).
    if (deferred > 0 && kept.lattice.occupancy() != fresh.occupancy()) ++stale_elsewhere;
    if (std::uniform_int_distribution<int>(0, 9)(rng_) != 0) return;
    ++full_checks;
    switch (full_checks % 3) {
      case 0: full(sim, sim.state().lattice, "state()"); break;
      case 1: full(sim, *sim.snapshot().lattice, "snapshot()"); break;
      default: {
        (void)sim.request_now();  // a caller about to plan
        full(sim, SimulationInternals::kept(sim).lattice, "request_now()");
      }
    }
    EXPECT_EQ(SimulationInternals::deferred(sim), 0);
  }
  void full(const Simulation& sim, const Lattice& seen, const char* reader) {
    const Lattice fresh = fresh_lattice(m_, sim);
    if (seen.occupancy() != fresh.occupancy()) {
      ++stale_full;
      ADD_FAILURE() << reader << " at step " << sim.progress().step << " shows a lattice that is out of date";
    }
    const SimState& s = SimulationInternals::kept(sim);
    std::vector<int> want;
    for (int i = 0; i < sim.world().body_count(); ++i) {
      want.clear();
      if (!m_.obstacles[static_cast<std::size_t>(i)].fixed) sim.world().cells(i, want);
      EXPECT_EQ(s.body_cells[static_cast<std::size_t>(i)], want) << reader << " step " << s.step << " body " << i;
    }
  }

  long stale_reads = 0, stale_full = 0, deferred_steps = 0, stale_elsewhere = 0, full_checks = 0;
  std::string first_stale;

 private:
  const Model& m_;
  std::mt19937 rng_;
};

TEST(LazyRasterise, WatchedCellsAreExactAndEveryReaderSeesTheWholeLattice) {
  long deferred_steps = 0, stale_elsewhere = 0, steps = 0, events = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const Scene scene = random_scene(seed, 12 + static_cast<int>(seed % 3) * 5, 0.0);
    const Model m = compile(load_scenario_text(scene.yaml, "lazy.yaml", "."));
    Simulation sim(m, make_scenario_planner(m));
    Checker check(m, seed);
    sim.add_observer(&check);
    sim.run();
    EXPECT_EQ(check.stale_reads, 0) << "seed " << seed << " radius " << scene.radius_m << ": first at " << check.first_stale;
    EXPECT_EQ(check.stale_full, 0) << "seed " << seed;
    EXPECT_GT(check.full_checks, 0) << "seed " << seed;
    deferred_steps += check.deferred_steps;
    stale_elsewhere += check.stale_elsewhere;
    steps += sim.progress().step;
    events += sim.progress().events;
  }
  // The scenes exercise the deferral: a third of the steps or more leave bodies for later, and
  // the kept lattice is then really out of date away from the watched cells (in the others the
  // robot plans, which rasterises everything); the robot replans round the traffic.
  EXPECT_GT(deferred_steps, steps / 3);
  EXPECT_GT(stale_elsewhere, steps / 3);
  EXPECT_GT(events, 24);
}

TEST(LazyRasterise, ASensorRangeDefersNothing) {
  // The perceived lattice is rebuilt from every body's cells each step: nothing can wait.
  const Scene scene = random_scene(7, 24, 6.0);
  const Model m = compile(load_scenario_text(scene.yaml, "lazy.yaml", "."));
  Simulation sim(m, make_scenario_planner(m));
  sim.start();
  for (int k = 0; k < 200 && sim.step();) {
    ++k;
    ASSERT_EQ(SimulationInternals::deferred(sim), 0) << "step " << k;
    ASSERT_EQ(SimulationInternals::kept(sim).lattice.occupancy(), fresh_lattice(m, sim).occupancy()) << "step " << k;
  }
}

// A planner that checks the lattice it is handed against a fresh rasterisation, then plans A*.
class CheckingPlanner : public Planner {
 public:
  CheckingPlanner(const Model& m, std::unique_ptr<Planner> inner) : m_(m), inner_(std::move(inner)) {}
  std::string_view name() const override { return inner_->name(); }
  PlanResult solve(const PlanRequest& request) override {
    ++plans;
    if (sim != nullptr && request.lattice->occupancy() != fresh_lattice(m_, *sim).occupancy()) ++stale;
    return inner_->solve(request);
  }
  const Simulation* sim = nullptr;
  long plans = 0, stale = 0;

 private:
  const Model& m_;
  std::unique_ptr<Planner> inner_;
};

TEST(LazyRasterise, APlannerIsHandedTheWholeLattice) {
  const Scene scene = random_scene(3, 40, 0.0);
  const Model m = compile(load_scenario_text(scene.yaml, "lazy.yaml", "."));
  auto planner = std::make_unique<CheckingPlanner>(m, make_scenario_planner(m));
  CheckingPlanner* checking = planner.get();
  Simulation sim(m, std::move(planner));
  checking->sim = &sim;
  sim.run();
  EXPECT_GT(checking->plans, 3);
  EXPECT_EQ(checking->stale, 0);
}

}  // namespace
}  // namespace dmiasim

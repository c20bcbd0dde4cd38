#include "sim/simulation.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>

#include "core/interrupt.h"
#include "planner/factory.h"

namespace dmiasim {

std::string_view to_string(Outcome o) {
  switch (o) {
    case Outcome::Running: return "running";
    case Outcome::Reached: return "reached";
    case Outcome::Timeout: return "timeout";
    case Outcome::NoPath: return "no_path";
    case Outcome::Interrupted: return "interrupted";
  }
  return "?";
}

std::string_view to_string(Trigger t) {
  switch (t) {
    case Trigger::Initial: return "initial";
    case Trigger::Danger: return "danger";
    case Trigger::Blocked: return "blocked";
  }
  return "?";
}

std::unique_ptr<Planner> make_scenario_planner(const Model& model) {
  return make_planner(model.spec.planner.algorithm, model.spec.planner, model.spec.seed);
}

Simulation::Simulation(const Model& model, std::unique_ptr<Planner> planner)
    : model_(model), planner_(std::move(planner)) {
  assert(planner_ != nullptr);
  world_ = std::make_unique<PhysicsWorld>(model_);
  state_.lattice = Lattice(model_.width, model_.height, model_.cell_m);
  for (int i = 0; i < state_.lattice.size(); ++i) {
    if (model_.static_blocked[static_cast<std::size_t>(i)] != 0) state_.lattice.set_static(state_.lattice.cell(i), true);
  }
  if (model_.spec.robot.sensor_range_m > 0.0) state_.perceived = state_.lattice;
  state_.body_cells.resize(static_cast<std::size_t>(world_->body_count()));
  state_.robot_cell = model_.spec.robot.start;
  state_.robot_m = state_.lattice.centre(state_.robot_cell);
  state_.entered.push_back(state_.robot_cell);
  state_.trail_m.push_back(state_.robot_m);
}

Simulation::~Simulation() = default;

const Lattice& Simulation::known() const {
  return model_.spec.robot.sensor_range_m > 0.0 ? state_.perceived : state_.lattice;
}

void Simulation::rasterise(bool all) {
  for (int i = 0; i < world_->body_count(); ++i) {
    if (model_.obstacles[static_cast<std::size_t>(i)].fixed) continue;  // already static cells
    const BodyState& b = world_->body(i);
    if (!all && !b.moved) continue;
    auto& cells = state_.body_cells[static_cast<std::size_t>(i)];
    for (int c : cells) state_.lattice.remove_dynamic(c);
    cells.clear();
    if (b.present) world_->cells(i, cells);
    for (int c : cells) state_.lattice.add_dynamic(c);
  }
}

bool Simulation::perceivable(int cell_index) const {
  const double range_m = model_.spec.robot.sensor_range_m;
  const Vec2 c = state_.lattice.centre(state_.lattice.cell(cell_index));
  return (c - state_.robot_m).squaredNorm() <= range_m * range_m;
}

void Simulation::refresh_perceived() {
  if (model_.spec.robot.sensor_range_m <= 0.0) return;
  Lattice& p = state_.perceived;
  p.clear_dynamic();
  for (const auto& cells : state_.body_cells) {
    for (int c : cells) {
      if (perceivable(c)) p.add_dynamic(c);
    }
  }
}

Termination Simulation::termination() const {
  Termination t;
  const PlannerSpec& ps = model_.spec.planner;
  const ClonalParams* clonal = nullptr;
  if (ps.algorithm == "dmia" || ps.algorithm == "dmia-repair") clonal = &ps.dmia;  // the hybrid reads planner.dmia
  if (ps.algorithm == "ais") clonal = &ps.ais;
  if (clonal != nullptr) {
    if (clonal->budget_ms > 0.0) t.budget_ms = clonal->budget_ms;
    t.max_iterations = clonal->max_generations;
  }
  return t;
}

void Simulation::plan(Trigger trigger, DangerInfo danger) {
  SimState& s = state_;
  const Lattice& lat = known();
  danger.radius = model_.spec.planner.dmia.danger_radius;  // Definition 3: R in cells

  PlanEvent ev;
  ev.index = static_cast<int>(events_.size());
  ev.step = s.step;
  ev.time_s = s.time_s;
  ev.trigger = trigger;
  ev.planner = std::string(planner_->name());
  ev.start = s.robot_cell;
  if (!s.memory.empty()) {
    ev.old_path.assign(s.memory.begin() + static_cast<std::ptrdiff_t>(s.path_index), s.memory.end());
  }
  ev.danger = danger;

  // Where the robot was heading before the plan, to keep going if the new path agrees.
  const bool at_centre = (s.robot_m - lat.centre(s.robot_cell)).squaredNorm() < 1e-18;
  const bool had_heading = !s.returning && s.path_index + 1 < s.memory.size();
  const Cell heading = had_heading ? s.memory[s.path_index + 1] : s.robot_cell;

  PlanRequest req;
  req.lattice = &lat;
  req.cost = &model_.spec.cost;
  req.start = s.robot_cell;
  req.goal = model_.spec.robot.goal;
  req.memory = &ev.old_path;
  req.danger = std::move(danger);
  req.termination = termination();
  req.step = s.step;
  const Stopwatch watch;
  ev.result = planner_->solve(req);
  ev.result.wall_ms = watch.elapsed_ms();
  s.plan_wall_ms.push_back(ev.result.wall_ms);
  if (trigger != Trigger::Initial) ++s.replans;

  if (has_path(ev.result.status) && !ev.result.path.empty() && ev.result.path.front() == s.robot_cell) {
    s.memory = ev.result.path;
    s.path_index = 0;
    s.last_plan_ok = true;
    s.returning = !at_centre && !(had_heading && s.memory.size() > 1 && s.memory[1] == heading);
  } else {
    s.memory.clear();  // no path: the robot waits and replans every step (trigger "blocked")
    s.path_index = 0;
    s.last_plan_ok = false;
    s.returning = !at_centre;
  }
  events_.push_back(std::move(ev));
  if (observer_ != nullptr) observer_->on_event(*this, events_.back());
}

DangerInfo Simulation::detect_danger() const {
  // Definition 2: a cell of the remaining memory cell occupied -> s = 1, a danger point.
  DangerInfo d;
  const Lattice& lat = known();
  const SimState& s = state_;
  for (std::size_t i = s.path_index + 1; i < s.memory.size(); ++i) {
    if (lat.occupied(s.memory[i])) {
      d.points.push_back(s.memory[i]);
      d.path_indices.push_back(static_cast<int>(i - s.path_index));  // index in the remaining memory
    }
  }
  return d;
}

Vec2 Simulation::advance_robot(std::vector<Cell>& newly_entered) {
  SimState& s = state_;
  Vec2 pos = s.robot_m;
  if (!s.last_plan_ok || s.memory.empty()) return pos;  // waiting for a path
  const Lattice& lat = known();
  double budget_m = model_.spec.robot.speed_mps * model_.spec.dt_s;  // distance this step
  while (budget_m > 0.0) {
    Vec2 target;
    if (s.returning) {
      target = lat.centre(s.memory[s.path_index]);
    } else {
      if (s.path_index + 1 >= s.memory.size()) break;  // at the goal
      const Cell next = s.memory[s.path_index + 1];
      if (lat.occupied(next)) break;  // never step into a cell occupied right now
      target = lat.centre(next);
    }
    const double d_m = (target - pos).norm();
    if (d_m <= budget_m) {
      pos = target;
      budget_m -= d_m;
      if (s.returning) {
        s.returning = false;
      } else {
        ++s.path_index;
        newly_entered.push_back(s.memory[s.path_index]);
      }
    } else {
      pos += (target - pos) * (budget_m / d_m);
      budget_m = 0.0;
    }
  }
  if (!s.memory.empty()) s.robot_cell = s.memory[s.path_index];
  return pos;
}

void Simulation::score_entries(const std::vector<Cell>& newly_entered) {
  // The executed F accumulated through evaluate(): the increment of entering c is
  // F(prev2, prev, c) - F(prev2, prev) on the lattice as it is now (the clearance of prev cancels).
  SimState& s = state_;
  const CostModel& m = model_.spec.cost;
  for (Cell c : newly_entered) {
    if (c == s.entered.back()) continue;
    std::array<Cell, 3> w{};
    std::size_t n = 0;
    if (s.entered.size() >= 2) w[n++] = s.entered[s.entered.size() - 2];
    w[n++] = s.entered.back();
    w[n++] = c;
    const CostBreakdown with = evaluate(m, s.lattice, std::span<const Cell>(w.data(), n));
    const CostBreakdown without = evaluate(m, s.lattice, std::span<const Cell>(w.data(), n - 1));
    s.executed.distance += with.distance - without.distance;
    s.executed.turns += with.turns - without.turns;
    s.executed.clearance += with.clearance - without.clearance;
    s.executed.total += with.total - without.total;
    s.entered.push_back(c);
  }
}

void Simulation::check_collisions() {
  SimState& s = state_;
  std::set<int> now;
  for (int id : world_->robot_overlaps()) now.insert(id);
  for (int id : now) {
    if (s.overlapping.count(id) != 0) continue;  // still the same contact
    Collision c;
    c.step = s.step;
    c.obstacle = id;
    c.id = id < 0 ? "map" : model_.spec.obstacles[static_cast<std::size_t>(model_.obstacles[static_cast<std::size_t>(id)].spec_index)].id;
    s.collisions.push_back(std::move(c));
  }
  s.overlapping = std::move(now);
}

void Simulation::start() {
  SimState& s = state_;
  rasterise(true);
  refresh_perceived();
  check_collisions();
  plan(Trigger::Initial, {});  // Step 0 / Step 1: the first memory cell
  if (s.last_plan_ok && s.memory.size() == 1) s.outcome = Outcome::Reached;
  if (s.outcome == Outcome::Running && model_.spec.max_steps <= 0) {
    s.outcome = s.last_plan_ok ? Outcome::Timeout : Outcome::NoPath;
  }
  if (observer_ != nullptr) observer_->on_step(*this);
}

bool Simulation::step() {
  SimState& s = state_;
  if (done()) return false;
  std::vector<Cell> newly_entered;
  const Vec2 target_m = advance_robot(newly_entered);
  const long k = s.step + 1;
  world_->step(k, target_m);
  s.step = k;
  // Rounded to the nanosecond so 58 * 0.1 prints as 5.8, not 5.800000000000001.
  s.time_s = std::round(static_cast<double>(k) * model_.spec.dt_s * 1e9) / 1e9;
  s.robot_m = target_m;
  s.trail_m.push_back(target_m);
  rasterise(false);
  refresh_perceived();
  score_entries(newly_entered);
  check_collisions();

  const Cell goal = model_.spec.robot.goal;
  const bool at_goal = s.last_plan_ok && !s.returning && s.memory[s.path_index] == goal &&
                       s.robot_m == s.lattice.centre(goal);
  if (at_goal) {
    s.outcome = Outcome::Reached;
  } else if (!s.last_plan_ok) {
    plan(Trigger::Blocked, {});
  } else {
    DangerInfo danger = detect_danger();  // Step 0: detect the change
    if (!danger.points.empty()) {
      ++s.danger_signals;  // Step 2: s = 1, c = c + 1
      plan(Trigger::Danger, std::move(danger));
    }
  }
  if (s.outcome == Outcome::Running && s.last_plan_ok && s.memory.size() == 1 && s.robot_m == s.lattice.centre(goal)) {
    s.outcome = Outcome::Reached;
  }
  if (s.outcome == Outcome::Running && k >= model_.spec.max_steps) {
    s.outcome = s.last_plan_ok ? Outcome::Timeout : Outcome::NoPath;
  }
  if (observer_ != nullptr) observer_->on_step(*this);
  return !done();
}

void Simulation::run() {
  start();
  // The signal handler only sets a flag; the step in progress always completes.
  while (!done()) {
    if (interrupt_requested()) {
      interrupt();
      break;
    }
    step();
  }
}

void Simulation::interrupt() {
  if (!done()) state_.outcome = Outcome::Interrupted;
}

Snapshot Simulation::snapshot(const PlanEvent* event) const {
  const SimState& s = state_;
  Snapshot snap;
  snap.lattice = &s.lattice;
  snap.step = s.step;
  snap.time_s = s.time_s;
  snap.is_event = event != nullptr;
  snap.event_index = event != nullptr ? event->index : -1;
  snap.change_counter = static_cast<int>(s.danger_signals) + 1;
  snap.bodies.resize(static_cast<std::size_t>(world_->body_count()));
  for (int i = 0; i < world_->body_count(); ++i) {
    BodySnapshot& b = snap.bodies[static_cast<std::size_t>(i)];
    const ObstacleModel& om = model_.obstacles[static_cast<std::size_t>(i)];
    const ObstacleSpec& os = model_.spec.obstacles[static_cast<std::size_t>(om.spec_index)];
    b.id = os.id;
    b.motion = os.motion;
    b.fixed = om.fixed;
    b.present = world_->body(i).present;
    if (b.present) world_->outline(i, b.outline);
  }
  snap.robot_m = s.robot_m;
  snap.robot_radius_m = model_.spec.robot.radius_m;
  snap.trail_m = s.trail_m;
  snap.start = model_.spec.robot.start;
  snap.goal = model_.spec.robot.goal;
  if (!s.memory.empty()) {
    snap.path.assign(s.memory.begin() + static_cast<std::ptrdiff_t>(s.path_index), s.memory.end());
  }
  const PlanEvent* last = event != nullptr ? event : (events_.empty() ? nullptr : &events_.back());
  if (event != nullptr) {
    snap.old_path = event->old_path;
    snap.danger = event->danger;
  }
  if (last != nullptr) {
    snap.cost = last->result.cost;
    snap.planner = last->planner;
    snap.generations = last->result.generations;
    snap.replan_ms = last->result.wall_ms;
  }
  return snap;
}

}  // namespace dmiasim

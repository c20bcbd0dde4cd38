#include "sim/simulation.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>

#include "core/interrupt.h"
#include "lattice/footprint.h"
#include "planner/factory.h"

namespace dmiasim {

std::string_view to_string(Outcome o) {
  switch (o) {
    case Outcome::Running: return "running";
    case Outcome::Reached: return "reached";
    case Outcome::Timeout: return "timeout";
    case Outcome::NoPath: return "no_path";
    case Outcome::Interrupted: return "interrupted";
    case Outcome::Error: return "error";
    case Outcome::PlannerError: return "planner_error";
    case Outcome::Infeasible: return "infeasible";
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

std::string_view to_string(WaitReason w) {
  switch (w) {
    case WaitReason::None: return "none";
    case WaitReason::Occupied: return "occupied";
    case WaitReason::NoPath: return "no_path";
    case WaitReason::Infeasible: return "infeasible";
  }
  return "?";
}

std::string_view to_string(CollisionKind k) { return k == CollisionKind::Robot ? "robot" : "obstacle"; }

std::unique_ptr<Planner> make_scenario_planner(const Model& model) {
  return make_planner(model.spec.planner.algorithm, model.spec.planner, model.spec.seed);
}

Simulation::Simulation(const Model& model, std::unique_ptr<Planner> planner)
    : model_(model), planner_(std::move(planner)) {
  assert(planner_ != nullptr);
  reads_danger_radius_ = planner_reads_danger_radius(std::string(planner_->name()));
  danger_radius_ = scenario_danger_radius(model_.spec.planner);
  world_ = std::make_unique<PhysicsWorld>(model_);
  state_.lattice = Lattice(model_.width, model_.height, model_.cell_m);
  for (int i = 0; i < state_.lattice.size(); ++i) {
    if (model_.static_blocked[static_cast<std::size_t>(i)] != 0) state_.lattice.set_static(state_.lattice.cell(i), true);
  }
  // Every planner, the danger check and the robot's stops see the robot's configuration space.
  state_.lattice.set_footprint(model_.spec.robot.radius_m);
  // nav2's inflation band beyond the footprint, priced by the clearance term B (cost/cost.h).
  if (!model_.inflation.empty()) state_.lattice.set_clearance_band(model_.inflation);
  if (model_.spec.robot.sensor_range_m > 0.0) state_.perceived = state_.lattice;
  state_.body_cells.resize(static_cast<std::size_t>(world_->body_count()));
  body_spans_.resize(state_.body_cells.size());
  kept_box_.resize(state_.body_cells.size());
  dirty_.assign(state_.body_cells.size(), 0);
  watch_lo_.resize(static_cast<std::size_t>(model_.height));
  watch_hi_.resize(static_cast<std::size_t>(model_.height));
  for (const CellOffset& o : state_.lattice.footprint()) {
    watch_margin_ = std::max(watch_margin_, std::max(std::abs(o.dx), std::abs(o.dy)) + 1);
  }
  for (int i = 0; i < world_->body_count(); ++i) body_states_.push_back(&world_->body(i));
  for (const ObstacleModel& om : model_.obstacles) fixed_.push_back(om.fixed ? 1 : 0);
  state_.robot_cell = model_.spec.robot.start;
  state_.heading = state_.robot_cell;
  state_.robot_m = state_.lattice.centre(state_.robot_cell);
  state_.last_entered = state_.robot_cell;
  state_.trail_m.push_back(state_.robot_m);
}

Simulation::~Simulation() = default;

void Simulation::add_observer(SimObserver* observer) {
  if (observer == nullptr || std::find(observers_.begin(), observers_.end(), observer) != observers_.end()) return;
  observers_.push_back(observer);
}

void Simulation::remove_observer(SimObserver* observer) {
  observers_.erase(std::remove(observers_.begin(), observers_.end(), observer), observers_.end());
}

const Lattice& Simulation::known() const {
  return model_.spec.robot.sensor_range_m > 0.0 ? state_.perceived : state_.lattice;
}

void Simulation::rasterise(bool all) {
  const SimState& s = state_;
  // Blocked, the loop plans or compares the whole known lattice every step; with a sensor range
  // it rebuilds the perceived lattice from every body's cells: then nothing is deferred.
  const bool everything = all || model_.spec.robot.sensor_range_m > 0.0 || !s.last_plan_ok || s.memory.empty();
  if (!everything && !watch_valid_) build_watch();
  const int bodies = world_->body_count();
  for (int i = 0; i < bodies; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (fixed_[u] != 0) continue;  // already static cells
    if (!all && !body_states_[u]->moved) continue;
    if (!everything) {
      CellBox now;
      // Neither where it is nor where the lattice has it comes near a watched cell: later. (A
      // step that left a body non-finite ended the run before this: every state here is finite.)
      if (!(body_cell_box(*body_states_[u], model_.cell_m, model_.width, model_.height, now) && watched(now)) &&
          !watched(kept_box_[u])) {
        if (dirty_[u] == 0) {
          dirty_[u] = 1;
          ++dirty_count_;
        }
        continue;
      }
    }
    rasterise_body(i);
  }
  if (everything) flush();
}

void Simulation::flush_dirty() const {
  const int bodies = world_->body_count();
  for (int i = 0; i < bodies && dirty_count_ != 0; ++i) {
    if (dirty_[static_cast<std::size_t>(i)] != 0) rasterise_body(i);
  }
}

void Simulation::rasterise_body(int i) const {
  const auto u = static_cast<std::size_t>(i);
  if (dirty_[u] != 0) {
    dirty_[u] = 0;
    --dirty_count_;
  }
  const BodyState& b = *body_states_[u];
  // A body that moved within its cells (most steps of most bodies) has the same row spans:
  // equal spans are equal cells, so the lattice and body_cells stay as they are.
  SpanList& spans = body_spans_[u];
  scratch_spans_.clear();
  if (b.present) world_->spans(i, scratch_spans_);
  if (spans.equals(scratch_spans_)) return;
  spans.assign(scratch_spans_);
  CellBox& box = kept_box_[u];
  box = CellBox{};
  for (const CellSpan& sp : scratch_spans_) {
    if (box.x0 > box.x1) {
      box = CellBox{sp.x_lo, sp.row, sp.x_hi, sp.row};
      continue;
    }
    box.x0 = std::min(box.x0, sp.x_lo), box.x1 = std::max(box.x1, sp.x_hi);
    box.y0 = std::min(box.y0, sp.row), box.y1 = std::max(box.y1, sp.row);
  }
  auto& cells = state_.body_cells[u];
  scratch_cells_.clear();
  span_cells(scratch_spans_, state_.lattice.width(), scratch_cells_);  // == world_->cells(i)
  // Old and new cells are both sorted: only the cells the body entered or left touch the
  // lattice. The entered ones go first, so that with a footprint no disc counter the body
  // keeps drops to zero in between; the lattice ends as removing all and adding all would
  // leave it, without flipping the cells the body stays on twice.
  auto old_it = cells.begin();
  for (const int c : scratch_cells_) {
    while (old_it != cells.end() && *old_it < c) ++old_it;
    if (old_it == cells.end() || *old_it != c) state_.lattice.add_dynamic(c);
  }
  auto new_it = scratch_cells_.begin();
  for (const int c : cells) {
    while (new_it != scratch_cells_.end() && *new_it < c) ++new_it;
    if (new_it == scratch_cells_.end() || *new_it != c) state_.lattice.remove_dynamic(c);
  }
  cells.swap(scratch_cells_);  // both buffers keep their capacity for the next steps
}

void Simulation::build_watch() {
  // Every cell the loop reads before its next plan (or drive()): the danger check over the
  // remaining memory cell and the robot's stops (memory cells from path_index, the robot's cell,
  // the cell ahead), and the executed cost of the cells it enters (memory cells, after the last
  // two executed ones). Each reads the occupancy of cells up to watch_margin_ away.
  const SimState& s = state_;
  const int w = model_.width, h = model_.height, r = watch_margin_;
  std::fill(watch_lo_.begin(), watch_lo_.end(), std::numeric_limits<int>::max());
  std::fill(watch_hi_.begin(), watch_hi_.end(), std::numeric_limits<int>::min());
  watch_y0_ = h;
  watch_y1_ = -1;
  auto add = [&](Cell c) {
    const int y0 = std::max(0, c.y - r), y1 = std::min(h - 1, c.y + r);
    const int x0 = std::max(0, c.x - r), x1 = std::min(w - 1, c.x + r);
    if (y0 > y1 || x0 > x1) return;
    watch_y0_ = std::min(watch_y0_, y0);
    watch_y1_ = std::max(watch_y1_, y1);
    for (int y = y0; y <= y1; ++y) {
      const auto u = static_cast<std::size_t>(y);
      watch_lo_[u] = std::min(watch_lo_[u], x0);
      watch_hi_[u] = std::max(watch_hi_[u], x1);
    }
  };
  for (std::size_t i = s.path_index; i < s.memory.size(); ++i) add(s.memory[i]);
  add(s.robot_cell);
  add(s.heading);
  add(s.last_entered);
  add(s.before_last_entered);
  watch_valid_ = true;
}

bool Simulation::watched(const CellBox& box) const {
  const int y0 = std::max(box.y0, watch_y0_), y1 = std::min(box.y1, watch_y1_);
  for (int y = y0; y <= y1; ++y) {
    const auto u = static_cast<std::size_t>(y);
    if (watch_lo_[u] <= box.x1 && box.x0 <= watch_hi_[u]) return true;
  }
  return false;
}

void Simulation::SpanList::assign(const std::vector<CellSpan>& spans) {
  size = spans.size();
  const std::size_t in_place = std::min(size, kInline);
  std::copy(spans.begin(), spans.begin() + static_cast<std::ptrdiff_t>(in_place), head.begin());
  rest.assign(spans.begin() + static_cast<std::ptrdiff_t>(in_place), spans.end());  // keeps its capacity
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
  return planner_termination(model_.spec.planner.algorithm, model_.spec.planner);
}

Cell Simulation::replan_start() const {
  const SimState& s = state_;
  const Lattice& lat = known();
  const bool at_centre = (s.robot_m - lat.centre(s.robot_cell)).squaredNorm() < 1e-18;
  // Between two centres: on into the cell ahead when it is free, never back (turning round mid-cell would undo a move
  // already driven).
  if (!at_centre && s.heading != s.robot_cell && lat.free(s.heading)) return s.heading;
  return s.robot_cell;
}

Path Simulation::remaining_from(Cell start) const {
  // The remaining memory cell: from its first cell, with the robot's cell in front when the robot
  // is approaching another cell's centre; then cut at `start`.
  const SimState& s = state_;
  Path rest;
  if (s.memory.empty()) return Path{start};
  if (s.approaching && s.memory[s.path_index] != s.robot_cell) rest.push_back(s.robot_cell);
  rest.insert(rest.end(), s.memory.begin() + static_cast<std::ptrdiff_t>(s.path_index), s.memory.end());
  const auto at = std::find(rest.begin(), rest.end(), start);
  if (at == rest.end()) return Path{start};
  rest.erase(rest.begin(), at);
  return rest;
}

DangerInfo Simulation::detect_danger(const Path& remaining) const {
  // Definition 2: a cell of the remaining memory cell occupied -> s = 1, a danger point.
  DangerInfo d;
  const Lattice& lat = known();
  for (std::size_t i = 1; i < remaining.size(); ++i) {
    if (lat.occupied(remaining[i])) {
      d.points.push_back(remaining[i]);
      d.path_indices.push_back(static_cast<int>(i));  // index in the remaining memory
    }
  }
  return d;
}

bool Simulation::memory_may_be_occupied() const {
  // remaining_from() keeps cells of the memory from path_index on, with the robot's cell in
  // front at most: when none of them is occupied, detect_danger() finds no danger point.
  const SimState& s = state_;
  const Lattice& lat = known();
  if (lat.occupied(s.robot_cell)) return true;
  for (std::size_t i = s.path_index; i < s.memory.size(); ++i) {
    if (lat.occupied(s.memory[i])) return true;
  }
  return false;
}

DangerInfo Simulation::danger_now() const {
  flush();
  DangerInfo d;
  if (state_.last_plan_ok) d = detect_danger(remaining_from(replan_start()));
  d.radius = danger_radius_;
  return d;
}

void Simulation::drive(Path path) {
  SimState& s = state_;
  assert(!done() && !path.empty() && path.front() == s.robot_cell);
  flush();  // the next step reads the new path's cells, which no watch has covered
  watch_valid_ = false;
  assert((s.robot_m - known().centre(s.robot_cell)).squaredNorm() < 1e-18);
  s.memory = std::move(path);
  s.held.clear();  // a driven path replaces a kept infeasible antibody
  s.path_index = 0;
  s.approaching = false;
  s.heading = s.robot_cell;
  s.last_plan_ok = true;
  s.last_status = PlanStatus::Approximate;
}

bool Simulation::blocked_unchanged(Cell start) const {
  const SimState& s = state_;
  if (s.last_status != PlanStatus::NoPath || start != nopath_start_) return false;
  const Lattice& lat = known();
  return lat.revision() == nopath_revision_ || lat.occupancy() == nopath_occupancy_;
}

Simulation::RequestParts Simulation::request_parts(DangerInfo danger) const {
  const SimState& s = state_;
  RequestParts r;
  r.start = replan_start();
  if (!s.memory.empty()) {
    r.memory = remaining_from(r.start);
  } else if (!s.held.empty()) {
    r.memory = s.held;  // Step 5: the last event's best antibody, though it was infeasible
  }
  r.memory_infeasible = s.memory.empty() && !s.held.empty();
  danger.radius = reads_danger_radius_ ? danger_radius_ : 0;  // Definition 3: R in cells
  r.danger = std::move(danger);
  r.termination = termination();
  r.step = s.step;
  return r;
}

void Simulation::plan(Trigger trigger, DangerInfo danger) {
  SimState& s = state_;
  flush();  // a planner reads the whole lattice
  watch_valid_ = false;  // and its answer is a new memory cell to watch
  const Lattice& lat = known();
  RequestParts parts = request_parts(std::move(danger));
  const Cell start = parts.start;

  PlanEvent ev;
  ev.index = static_cast<int>(s.events);
  ev.step = s.step;
  ev.time_s = s.time_s;
  ev.trigger = trigger;
  ev.planner = std::string(planner_->name());
  ev.start = start;
  ev.old_path = std::move(parts.memory);
  ev.memory_infeasible = parts.memory_infeasible;
  ev.danger = parts.danger;
  ev.danger.radius = danger_radius_;  // events record R whichever planner runs

  PlanRequest req;
  req.lattice = &lat;
  req.cost = &model_.spec.cost;
  req.start = start;
  req.goal = model_.spec.robot.goal;
  req.memory = &ev.old_path;
  req.memory_infeasible = parts.memory_infeasible;
  req.danger = std::move(parts.danger);
  req.termination = parts.termination;
  req.step = parts.step;
  const Stopwatch watch;
  ev.result = planner_->solve(req);
  ev.result.wall_ms = watch.elapsed_ms();
  s.plan_wall_ms.push_back(ev.result.wall_ms);
  s.fallbacks += ev.result.global_fallback ? 1 : 0;
  s.infeasible_events += ev.result.status == PlanStatus::Infeasible ? 1 : 0;
  s.evaluations += ev.result.evaluations;
  s.local_searches += ev.result.local_searches;
  s.walk_steps += ev.result.walk_steps;
  s.reachability_checks += ev.result.reachability_checks;
  s.exact_searches += ev.result.exact_searches;
  s.plan_evaluations.push_back(ev.result.evaluations);
  if (trigger != Trigger::Initial) ++s.replans;
  ++s.events;
  s.last_status = ev.result.status;

  const bool at_start_centre = (s.robot_m - lat.centre(start)).squaredNorm() < 1e-18;
  if (has_path(ev.result.status) && !ev.result.path.empty() && ev.result.path.front() == start) {
    s.memory = ev.result.path;
    s.held.clear();
    s.path_index = 0;
    s.last_plan_ok = true;
    // Mid-cell: on to the centre of the cell ahead, or (it was occupied) back to the last one.
    s.approaching = !at_start_centre;
    s.heading = start;
  } else {
    s.memory.clear();  // no path: the robot waits where it is (trigger "blocked" next step)
    // An infeasible best antibody is kept for the next event (never driven); anything else is not.
    s.held.clear();
    if (ev.result.status == PlanStatus::Infeasible && !ev.result.path.empty() && ev.result.path.front() == start) {
      s.held = ev.result.path;
    }
    s.path_index = 0;
    s.last_plan_ok = false;
    s.approaching = false;
    if (ev.result.status == PlanStatus::NoPath) {
      nopath_start_ = start;
      nopath_revision_ = lat.revision();
      nopath_occupancy_ = lat.occupancy();
    }
  }
  if (keep_events_) events_.push_back(ev);
  last_event_ = std::move(ev);
  for (SimObserver* o : observers_) o->on_event(*this, *last_event_);
}

bool Simulation::goal_reachable_for_good() {
  // Cells blocked for good: static map cells, fixed obstacles, and obstacles present now whose
  // kind's body can never move (BodyModel::Static) and that no schedule entry removes or moves.
  // Everything else (movers, bouncing bodies, crawlers, scheduled bodies) may move away, so it never
  // makes a goal unreachable for good. One byte a cell holds it all (no Lattice copy): bit
  // kObstacle, bit kOccupied (the robot's configuration space, as a Lattice with these static cells
  // and the robot's footprint has it) and bit kSeen of the flood fill.
  constexpr std::uint8_t kObstacle = 1, kOccupied = 2, kSeen = 4;
  const int width = model_.width, height = model_.height;
  std::vector<std::uint8_t> cells(model_.static_blocked.size(), 0);
  for (std::size_t i = 0; i < cells.size(); ++i) cells[i] = model_.static_blocked[i] != 0 ? kObstacle : 0;
  for (int i = 0; i < world_->body_count(); ++i) {
    const ObstacleModel& om = model_.obstacles[static_cast<std::size_t>(i)];
    const ObstacleSpec& os = model_.spec.obstacles[static_cast<std::size_t>(om.spec_index)];
    if (om.fixed || body_can_move(obstacle_kind(os.motion).body) || !world_->body(i).present) continue;
    const bool stays = std::none_of(os.schedule.begin(), os.schedule.end(), [](const ScheduleSpec& e) {
      return e.action == ScheduleAction::Disappear || e.action == ScheduleAction::Jump;
    });
    if (!stays) continue;
    for (int c : state_.body_cells[static_cast<std::size_t>(i)]) cells[static_cast<std::size_t>(c)] |= kObstacle;
  }
  // The robot's centre keeps its radius from them.
  mark_footprint_occupancy(cells, width, height, model_.cell_m, model_.spec.robot.radius_m, kObstacle, kOccupied);
  auto at = [&](Cell c) -> std::uint8_t& { return cells[static_cast<std::size_t>(c.y) * width + c.x]; };
  auto open = [&](Cell c) { return (at(c) & kOccupied) == 0; };  // c inside
  auto inside_and_open = [&](Cell c) { return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height && open(c); };
  const Cell start = model_.spec.robot.start, goal = model_.spec.robot.goal;
  const CostModel& cost = model_.spec.cost;
  const int dirs = cost.connectivity == Connectivity::Four ? 4 : 8;
  std::vector<int> stack;
  // Flood fill by the planners' own move rule (move_allowed(): connectivity, no corner cutting),
  // until `target` is reached; the count is of the whole region when it is not.
  auto region = [&](Cell from, Cell target, bool& found) {
    for (std::uint8_t& c : cells) c = static_cast<std::uint8_t>(c & ~kSeen);
    stack.assign(1, from.y * width + from.x);
    at(from) |= kSeen;
    long count = 0;
    found = false;
    while (!stack.empty()) {
      // A signal during the fill of a huge lattice: stop at once and let the run end as
      // interrupted (the first plan polls the same flag), rather than finish the fill first.
      if ((count & 0xFFFF) == 0xFFFF && interrupt_requested()) {
        found = true;
        return count;
      }
      const int i = stack.back();
      stack.pop_back();
      const Cell c{i % width, i / width};
      ++count;
      if (c == target) {
        found = true;
        return count;
      }
      for (int k = 0; k < dirs; ++k) {
        // Four-connected: the even directions only (the odd ones are diagonal).
        const int d = dirs == 4 ? 2 * k : k;
        const Cell n{c.x + kDirX[d], c.y + kDirY[d]};
        if (!move_allowed_on(cost, inside_and_open, c, n) || (at(n) & kSeen) != 0) continue;
        at(n) |= kSeen;
        stack.push_back(n.y * width + n.x);
      }
    }
    return count;
  };
  if (!open(start) || !open(goal)) {
    const bool at_start = !open(start);
    const Cell c = at_start ? start : goal;
    state_.outcome_reason = std::string(at_start ? "the start" : "the goal") + " (" + std::to_string(c.x) + ", " +
                            std::to_string(c.y) + ") lies " +
                            ((at(c) & kObstacle) != 0 ? "under" : "within the robot's radius of") +
                            " a static obstacle that never leaves";
    return false;
  }
  bool found = false;
  const long from_start = region(start, goal, found);
  if (found) return true;
  bool back = false;
  const long from_goal = region(goal, start, back);
  state_.outcome_reason = "the goal (" + std::to_string(goal.x) + ", " + std::to_string(goal.y) +
                          ") can never be reached from the start (" + std::to_string(start.x) + ", " +
                          std::to_string(start.y) + "): the static map" +
                          " (map cells, fixed obstacles and static obstacles no schedule removes) separates them;" +
                          " the start's region has " + std::to_string(from_start) + " cells, the goal's " +
                          std::to_string(from_goal) + " (" + std::to_string(static_cast<int>(cost.connectivity)) +
                          "-connected, no corner cutting)";
  return false;
}

Vec2 Simulation::advance_robot(std::vector<Cell>& newly_entered) {
  SimState& s = state_;
  Vec2 pos = s.robot_m;
  s.waiting = WaitReason::None;
  if (!s.last_plan_ok || s.memory.empty()) {  // waiting for a path
    s.waiting = s.last_status == PlanStatus::NoPath || s.last_status == PlanStatus::InvalidStart ||
                        s.last_status == PlanStatus::InvalidGoal
                    ? WaitReason::NoPath
                    : WaitReason::Infeasible;
    return pos;
  }
  const Lattice& lat = known();
  double budget_m = model_.spec.robot.speed_mps * model_.spec.dt_s;  // distance this step
  bool blocked = false;
  while (budget_m > 0.0) {
    std::size_t target_index = s.path_index;
    if (!s.approaching) {
      if (s.path_index + 1 >= s.memory.size()) break;  // at the goal
      target_index = s.path_index + 1;
    }
    const Cell next = s.memory[target_index];
    // Never step into a cell occupied right now (backing up into the robot's own cell is allowed).
    if (next != s.robot_cell && lat.occupied(next)) {
      blocked = true;
      break;
    }
    const Vec2 target = lat.centre(next);
    s.heading = next;
    const double d_m = (target - pos).norm();
    if (d_m <= budget_m) {
      pos = target;
      budget_m -= d_m;
      s.path_index = target_index;
      s.approaching = false;
      s.robot_cell = next;
      s.heading = next;
      newly_entered.push_back(next);
    } else {
      pos += (target - pos) * (budget_m / d_m);
      budget_m = 0.0;
    }
  }
  if (blocked && pos == s.robot_m) s.waiting = WaitReason::Occupied;
  return pos;
}

void Simulation::score_entries(const std::vector<Cell>& newly_entered) {
  // The executed F accumulated through evaluate(): the increment of entering c is
  // F(prev2, prev, c) - F(prev2, prev) on the lattice as it is now (the clearance of prev cancels).
  SimState& s = state_;
  const CostModel& m = model_.spec.cost;
  for (Cell c : newly_entered) {
    if (c == s.last_entered) continue;
    std::array<Cell, 3> w{};
    std::size_t n = 0;
    if (s.cells_entered >= 2) w[n++] = s.before_last_entered;
    w[n++] = s.last_entered;
    w[n++] = c;
    const CostBreakdown with = evaluate(m, s.lattice, std::span<const Cell>(w.data(), n));
    const CostBreakdown without = evaluate(m, s.lattice, std::span<const Cell>(w.data(), n - 1));
    s.executed.distance += with.distance - without.distance;
    s.executed.turns += with.turns - without.turns;
    s.executed.clearance += with.clearance - without.clearance;
    s.executed.band += with.band - without.band;
    s.executed.banded = with.banded;
    s.executed.total += with.total - without.total;
    s.before_last_entered = s.last_entered;
    s.last_entered = c;
    ++s.cells_entered;
  }
}

void Simulation::check_collisions(const Vec2& before_m, bool robot_moved) {
  SimState& s = state_;
  std::set<int> now;
  for (int id : world_->robot_overlaps()) now.insert(id);
  std::vector<int> had_it_stayed;  // computed only when a new contact needs it
  bool computed = false;
  for (int id : now) {
    if (s.overlapping.count(id) != 0) continue;  // still the same contact
    Collision c;
    c.step = s.step;
    c.obstacle = id;
    c.id = id < 0 ? "map" : model_.spec.obstacles[static_cast<std::size_t>(model_.obstacles[static_cast<std::size_t>(id)].spec_index)].id;
    // Who moved into whom: would the contact be there had the robot stood still this step?
    c.kind = CollisionKind::Obstacle;
    if (robot_moved) {
      if (!computed) {
        had_it_stayed = world_->overlaps_at(before_m);
        computed = true;
      }
      if (std::find(had_it_stayed.begin(), had_it_stayed.end(), id) == had_it_stayed.end()) c.kind = CollisionKind::Robot;
    }
    ++s.collisions_total;
    ++(c.kind == CollisionKind::Robot ? s.collisions_robot : s.collisions_obstacle);
    if (s.collisions.size() < kMaxListedCollisions) s.collisions.push_back(std::move(c));
  }
  s.overlapping = std::move(now);
}

void Simulation::add_trail_point(const Vec2& p_m) {
  // One point per trail_stride steps; when full, every second point goes and the stride doubles.
  SimState& s = state_;
  if (s.step % s.trail_stride != 0) return;
  if (s.trail_m.size() >= kTrailMaxPoints) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < s.trail_m.size(); i += 2) s.trail_m[kept++] = s.trail_m[i];
    s.trail_m.resize(kept);
    s.trail_stride *= 2;
    if (s.step % s.trail_stride != 0) return;
  }
  s.trail_m.push_back(p_m);
}

Outcome Simulation::timeout_outcome() const {
  const SimState& s = state_;
  if (s.last_plan_ok) return Outcome::Timeout;
  return s.last_status == PlanStatus::Infeasible ? Outcome::Infeasible : Outcome::NoPath;
}

void Simulation::start() {
  SimState& s = state_;
  rasterise(true);
  refresh_perceived();
  check_collisions(s.robot_m, false);
  if (!goal_reachable_for_good()) {
    // Said before the first step; no planner is asked (it could only answer no path).
    s.outcome = Outcome::NoPath;
    s.last_status = PlanStatus::NoPath;
    for (SimObserver* o : observers_) o->on_step(*this);
    return;
  }
  plan(Trigger::Initial, {});  // Step 0 / Step 1: the first memory cell
  // A one-cell plan is the goal itself (a planner's path ends there); drive() may hold the robot
  // elsewhere with one cell.
  if (s.last_plan_ok && s.memory.size() == 1 && s.memory.front() == model_.spec.robot.goal) s.outcome = Outcome::Reached;
  if (s.outcome == Outcome::Running && model_.spec.max_steps <= 0) s.outcome = timeout_outcome();
  for (SimObserver* o : observers_) o->on_step(*this);
}

bool Simulation::step() {
  SimState& s = state_;
  if (done()) return false;
  std::vector<Cell>& newly_entered = s.entered_this_step;
  newly_entered.clear();
  const Vec2 before_m = s.robot_m;
  const Vec2 target_m = advance_robot(newly_entered);
  const long k = s.step + 1;
  world_->step(k, target_m);
  s.step = k;
  // Rounded to the nanosecond so 58 * 0.1 prints as 5.8, not 5.800000000000001.
  s.time_s = std::round(static_cast<double>(k) * model_.spec.dt_s * 1e9) / 1e9;
  s.robot_m = target_m;
  add_trail_point(target_m);
  s.wait_streak = s.waiting != WaitReason::None ? s.wait_streak + 1 : 0;
  if (s.waiting != WaitReason::None) {
    ++s.wait_steps;
    ++(s.waiting == WaitReason::Occupied ? s.wait_steps_occupied
                                         : (s.waiting == WaitReason::NoPath ? s.wait_steps_no_path : s.wait_steps_infeasible));
  }
  if (!world_->fault().empty()) {
    // Never rasterise a non-finite body (Box2D's state can turn NaN, e.g. friction 1e20): end the run with what it has.
    // Bodies deferred in earlier steps are rasterised by the next reader at this step's poses (the failed one has no
    // cells then), where rasterising every step would have left the last good step's cells.
    s.outcome = Outcome::Error;
    s.outcome_reason = world_->fault();
    for (SimObserver* o : observers_) o->on_step(*this);
    return false;
  }
  rasterise(false);
  refresh_perceived();
  score_entries(newly_entered);
  check_collisions(before_m, target_m != before_m);

  const Cell goal = model_.spec.robot.goal;
  const bool at_goal = s.robot_cell == goal && s.robot_m == s.lattice.centre(goal);
  if (at_goal) {
    s.outcome = Outcome::Reached;
  } else if (!s.last_plan_ok) {
    // Blocked: ask again, unless the last answer proved there is no path and nothing changed.
    if (!blocked_unchanged(replan_start())) plan(Trigger::Blocked, {});
  } else if (memory_may_be_occupied()) {
    const Path remaining = remaining_from(replan_start());
    DangerInfo danger = detect_danger(remaining);  // Step 0: detect the change
    if (!danger.points.empty()) {
      ++s.danger_signals;  // Step 2: s = 1, c = c + 1
      plan(Trigger::Danger, std::move(danger));
    }
  }
  if (s.outcome == Outcome::Running && s.last_plan_ok && s.memory.size() == 1 && s.robot_m == s.lattice.centre(goal)) {
    s.outcome = Outcome::Reached;
  }
  if (s.outcome == Outcome::Running && k >= model_.spec.max_steps) s.outcome = timeout_outcome();
  for (SimObserver* o : observers_) o->on_step(*this);
  return !done();
}

void Simulation::run() {
  try {
    start();
    // The signal handler only sets a flag; the step in progress always completes.
    while (!done()) {
      if (interrupt_requested()) {
        interrupt();
        break;
      }
      step();
    }
  } catch (const PlannerError& e) {
    fail(e.what());  // the observers have seen every whole step and event so far
  }
}

void Simulation::interrupt() {
  if (!done()) state_.outcome = Outcome::Interrupted;
}

void Simulation::fail(std::string message) {
  if (done()) return;
  state_.outcome = Outcome::PlannerError;
  state_.error = std::move(message);
}

Snapshot Simulation::snapshot(const PlanEvent* event) const {
  flush();  // a frame draws the whole lattice
  const SimState& s = state_;
  Snapshot snap;
  snap.lattice = &s.lattice;
  snap.sensor_range_m = model_.spec.robot.sensor_range_m;
  if (snap.sensor_range_m > 0.0) snap.perceived = &s.perceived;
  snap.step = s.step;
  snap.time_s = s.time_s;
  snap.is_event = event != nullptr;
  snap.event_index = event != nullptr ? event->index : -1;
  snap.change_counter = static_cast<int>(s.danger_signals) + 1;
  snap.danger_signals = s.danger_signals;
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
    // Fixed bodies are part of the static map, which the robot always knows.
    if (snap.sensor_range_m > 0.0 && !b.fixed && static_cast<std::size_t>(i) < s.body_cells.size()) {
      const auto& cells = s.body_cells[static_cast<std::size_t>(i)];
      b.seen = std::any_of(cells.begin(), cells.end(), [this](int c) { return perceivable(c); });
    }
  }
  snap.robot_m = s.robot_m;
  snap.robot_radius_m = model_.spec.robot.radius_m;
  snap.trail_m = s.trail_m;
  snap.executed = s.executed;
  // A waiting robot (its wait steps) is drawn as waiting, with the current streak.
  if (s.outcome != Outcome::Reached) {
    snap.wait_steps = s.wait_streak;
    snap.waiting = s.waiting != WaitReason::None || !s.last_plan_ok;
  }
  snap.start = model_.spec.robot.start;
  snap.goal = model_.spec.robot.goal;
  if (!s.memory.empty()) {
    snap.path.assign(s.memory.begin() + static_cast<std::ptrdiff_t>(s.path_index), s.memory.end());
  }
  snap.held = s.held;
  // The latest event (this one on an event frame) stays in step frames until the next one.
  const PlanEvent* last = event != nullptr ? event : last_event();
  snap.weights = model_.spec.cost.weights;
  snap.show_wall_time = model_.spec.output.frame_wall_time;
  if (last != nullptr) {
    snap.old_path = last->old_path;
    snap.danger = last->danger;
    snap.event_step = last->step;
    snap.event_age_steps = s.step - last->step;
    snap.has_path = has_path(last->result.status);
    snap.plan_status = std::string(to_string(last->result.status));
    snap.cost = last->result.cost;
    snap.planner = last->planner;
    snap.generations = last->result.generations;
    snap.radius_used = last->result.radius_used;
    snap.replan_ms = last->result.wall_ms;
  }
  return snap;
}

}  // namespace dmiasim

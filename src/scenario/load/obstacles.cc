// The `obstacles` section: ids, types, shapes, poses and schedules; each kind reads its own keys
// (scenario/obstacle_kind.h) through FieldKeys below.
#include "core/number_text.h"
#include "scenario/load/internal.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <optional>

#include "core/polygon.h"

namespace dmiasim::load {

namespace {

NumRange num_range(const KeyRange& k) { return NumRange{k.lo, k.hi, k.lo_open, k.hi_open}; }
KeyRange key_range_of(const NumRange& n) { return KeyRange{n.lo, n.hi, n.lo_open, n.hi_open}; }

/// A kind's view of one YAML map of its keys (scenario/obstacle_kind.h): the loader's own
/// readers, so a kind's key fails with the same file:line:col messages as every other key.
class FieldKeys final : public KindKeys {
 public:
  using ChainReader = std::function<std::vector<Cell>(const YAML::Node&, const std::string&)>;

  FieldKeys(const Reader& r, const Fields& f, const ScenarioSpec& s, ChainReader chain)
      : r_(r), f_(f), s_(s), chain_(std::move(chain)) {}
  FieldKeys(const Reader& r, const YAML::Node& n, const std::string& path, std::vector<std::string> allowed,
            const ScenarioSpec& s, ChainReader chain)
      : r_(r), own_(std::in_place, r, n, path, std::move(allowed)), f_(*own_), s_(s), chain_(std::move(chain)) {}

  bool has(std::string_view key) const override { return f_.has(key); }
  std::string path(std::string_view key) const override { return f_.path(key); }
  void require(std::string_view key, const std::string& hint) const override { (void)f_.need(key, hint); }
  double number(std::string_view key, const KeyRange& range) const override {
    return read_number(r_, value(key, num_range(range).text()), f_.path(key), num_range(range));
  }
  bool flag(std::string_view key) const override { return read_bool(r_, value(key, "true or false"), f_.path(key)); }
  Vec2 vec2(std::string_view key, const KeyRange& range) const override {
    return read_vec2(r_, value(key, "[x, y]"), f_.path(key), num_range(range));
  }
  std::vector<Vec2> points(std::string_view key, const std::string& of_what, std::size_t min_n,
                           const KeyRange& range) const override {
    const YAML::Node n = value(key, "[[x, y], ...]");
    const std::string p = f_.path(key);
    need_list(r_, n, p, of_what, min_n, kMaxListEntries);
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(read_vec2(r_, n[i], index_path(p, i), num_range(range)));
    return out;
  }
  std::size_t choice(std::string_view key, const std::vector<std::string>& names,
                     const std::string& noun) const override {
    return read_enum(r_, value(key, join_list(names, " | ")), f_.path(key), names, noun);
  }
  std::vector<Cell> chain(std::string_view key) const override {
    return chain_(value(key, "[[x, y], ...] (head first)"), f_.path(key));
  }
  std::unique_ptr<KindKeys> map(std::string_view key, std::vector<std::string> allowed,
                                const std::string& hint) const override {
    return std::make_unique<FieldKeys>(r_, value(key, hint), f_.path(key), std::move(allowed), s_, chain_);
  }
  [[noreturn]] void fail_key(std::string_view key, const std::string& problem, const std::string& fix) const override {
    r_.fail(f_.key_node(key), f_.path(key), problem, fix);
  }
  [[noreturn]] void fail_value(std::string_view key, const std::string& problem,
                               const std::string& fix) const override {
    r_.fail(f_.has(key) ? *f_.get(key) : f_.node(), f_.path(key), problem, fix);
  }
  const ScenarioSpec& scenario() const override { return s_; }

 private:
  YAML::Node value(std::string_view key, const std::string& hint) const { return f_.need(key, hint); }

  const Reader& r_;
  std::optional<Fields> own_;
  const Fields& f_;
  const ScenarioSpec& s_;
  ChainReader chain_;
};

}  // namespace

void Loader::read_obstacles(const YAML::Node& n, ScenarioSpec& s) {
  if (n.IsNull()) return;  // `obstacles:` with nothing after it
  need_list(r_, n, "obstacles", "obstacles", 0, kMaxObstacles);
  std::map<std::string, std::size_t> ids;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = index_path("obstacles", i);
    ObstacleSpec o = read_obstacle(n[i], p, s);
    const auto [it, fresh] = ids.emplace(o.id, i);
    if (!fresh) {
      r_.fail(n[i]["id"], p + ".id", "duplicate id '" + printable(o.id) + "' (also obstacles[" + std::to_string(it->second) + "])",
              "give every obstacle its own id");
    }
    s.obstacles.push_back(std::move(o));
  }
}

ObstacleSpec Loader::read_obstacle(const YAML::Node& n, const std::string& p, const ScenarioSpec& s) {
  // Every kind's keys are known to the map check; a key of another kind is caught below.
  const std::vector<std::string> kind_names = obstacle_kind_names();
  std::vector<std::string> all = {"id", "type"};
  for (std::size_t k = 0; k < kind_names.size(); ++k) {
    for (const std::string& key : obstacle_kind(MotionKind{static_cast<std::uint16_t>(k)}).keys)
      if (std::find(all.begin(), all.end(), key) == all.end()) all.push_back(key);
  }
  all.insert(all.end(), {"present", "schedule"});
  Fields f(r_, n, p, all);
  ObstacleSpec o;
  o.loc = r_.loc(n);
  const YAML::Node idn = f.need("id", "<a name>");
  o.id = read_string(r_, idn, p + ".id");
  if (o.id.empty()) r_.fail(idn, p + ".id", "empty id", "give the obstacle a name");
  if (auto v = f.get("type"))
    o.motion.index = static_cast<std::uint16_t>(read_enum(r_, *v, p + ".type", kind_names, "type"));
  const ObstacleKind& kind = obstacle_kind(o.motion);
  const std::string& type_name = kind.name;

  // Keys that belong to another motion type are mistakes, not silently ignored.
  std::vector<std::string> allowed = {"id", "type", "present", "schedule"};
  allowed.insert(allowed.end(), kind.keys.begin(), kind.keys.end());
  for (const std::string& key : f.keys()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      r_.fail(f.key_node(key), f.path(key), "not used by an obstacle of type " + type_name,
              "allowed for " + type_name + ": " + join_list(allowed));
    }
  }

  if (kind.body != BodyModel::Cells) {
    read_shape(f.need("shape", "{box: [width_m, height_m]}, {circle: radius_m} or {polygon: [[x, y], ...]}"),
               p + ".shape", o.shape);
    if (auto v = f.get("pose")) {
      o.pose = read_pose(*v, p + ".pose", false);
    }
  }
  if (kind.read) {
    const FieldKeys keys(r_, f, s,
                         [&](const YAML::Node& cells, const std::string& path) { return read_chain(cells, path, s); });
    kind.read(keys, o);
  }
  if (auto v = f.get("present")) o.present = read_bool(r_, *v, p + ".present");
  if (auto v = f.get("schedule")) read_schedule(*v, p + ".schedule", s, o);
  return o;
}

void Loader::read_shape(const YAML::Node& n, const std::string& p, ShapeSpec& sh) {
  Fields f(r_, n, p, {"polygon", "box", "circle"});
  const std::vector<std::string> keys = f.keys();
  if (keys.size() != 1) {
    r_.fail(n, p, keys.empty() ? "no shape given" : "more than one shape given (" + join_list(keys) + ")",
            "give exactly one of polygon, box, circle");
  }
  if (auto v = f.get("polygon")) {
    const std::string pp = p + ".polygon";
    sh.kind = ShapeKind::Polygon;
    need_list(r_, *v, pp, "vertices", 3, kMaxPolygonVertices);
    for (std::size_t i = 0; i < v->size(); ++i) sh.vertices_m.push_back(read_vec2(r_, (*v)[i], index_path(pp, i), kPositionRange));
    if (auto why = polygon_problem(sh.vertices_m, 0.01, static_cast<int>(kMaxPolygonVertices))) {
      r_.fail(*v, pp, *why, "allowed: a simple polygon (edges meet only at shared corners, no zero area) of 3 to 1024 vertices");
    }
  } else if (auto b = f.get("box")) {
    sh.kind = ShapeKind::Box;
    const Vec2 size = read_vec2(r_, *b, p + ".box", kSizeRange);
    sh.half_width_m = size.x() / 2.0;
    sh.half_height_m = size.y() / 2.0;
  } else if (auto c = f.get("circle")) {
    sh.kind = ShapeKind::Circle;
    sh.radius_m = read_number(r_, *c, p + ".circle", kSizeRange);
  }
}

PoseSpec Loader::read_pose(const YAML::Node& n, const std::string& p, bool need_position) {
  Fields f(r_, n, p, {"position_m", "angle_deg"});
  PoseSpec pose;
  if (need_position) {
    pose.position_m = read_vec2(r_, f.need("position_m", "[x, y]"), p + ".position_m", kPositionRange);
  } else if (auto v = f.get("position_m")) {
    pose.position_m = read_vec2(r_, *v, p + ".position_m", kPositionRange);
  }
  if (auto v = f.get("angle_deg")) pose.angle_deg = read_number(r_, *v, p + ".angle_deg", kAngleRange);
  return pose;
}

/// A crawler body: head first, each cell sharing a side with the previous, no repeats, all free.
std::vector<Cell> Loader::read_chain(const YAML::Node& n, const std::string& p, const ScenarioSpec& s) {
  need_list(r_, n, p, "cells", 1, kMaxListEntries);
  std::vector<Cell> cells;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string ip = index_path(p, i);
    const Cell c = read_free_cell(n[i], ip, s);
    for (std::size_t j = 0; j < cells.size(); ++j) {
      if (cells[j] == c) r_.fail(n[i], ip, "cell " + cell_text(c) + " repeats " + index_path(p, j), "a crawler visits each cell once");
    }
    if (i > 0) {
      const Cell b = cells.back();
      if (std::abs(c.x - b.x) + std::abs(c.y - b.y) != 1) {
        r_.fail(n[i], ip, "cell " + cell_text(c) + " does not share a side with " + cell_text(b),
                "a crawler is a 4-connected chain, head first");
      }
    }
    cells.push_back(c);
  }
  return cells;
}

/// Step k has time k * dt_s; `at_s` is the first step whose time is >= at_s.
long Loader::step_at(double at_s, double dt_s) const {
  double k = std::ceil(at_s / dt_s);
  while (k > 0 && (k - 1) * dt_s >= at_s) k -= 1;
  while (k * dt_s < at_s) k += 1;
  return static_cast<long>(k);
}

void Loader::read_schedule(const YAML::Node& n, const std::string& p, const ScenarioSpec& s, ObstacleSpec& o) {
  if (n.IsNull()) return;
  need_list(r_, n, p, "schedule entries", 0, kMaxListEntries);
  // A cell body jumps to new cells, any other to a new pose.
  const ObstacleKind& kind = obstacle_kind(o.motion);
  const bool cell_body = kind.body == BodyModel::Cells;
  const std::string a_kind = "a " + kind.name;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string ip = index_path(p, i);
    Fields f(r_, n[i], ip, {"at_step", "at_s", "action", "pose", "cells"});
    ScheduleSpec e;
    e.loc = r_.loc(n[i]);
    if (f.has("at_step") == f.has("at_s")) {
      r_.fail(n[i], ip, f.has("at_s") ? "has both at_step and at_s" : "has neither at_step nor at_s",
              "give exactly one: at_step: <step> or at_s: <seconds>");
    }
    if (auto v = f.get("at_step")) e.step = static_cast<long>(read_int(r_, *v, ip + ".at_step", 0, kMaxSteps));
    if (auto v = f.get("at_s")) {
      const double t = read_number(r_, *v, ip + ".at_s", NumRange{0.0, static_cast<double>(kMaxSteps) * s.dt_s, false, false});
      e.step = step_at(t, s.dt_s);
    }
    e.action = static_cast<ScheduleAction>(read_enum(r_, f.need("action", "appear, disappear or jump"), ip + ".action",
                                                     kActionNames, "action"));
    const std::string used = cell_body ? "cells" : "pose";
    const std::string unused = cell_body ? "pose" : "cells";
    if (f.has(unused)) {
      r_.fail(
          f.key_node(unused), f.path(unused), "not used by " + (cell_body ? a_kind : std::string("a non-crawler")),
          cell_body ? a_kind + " jumps to new cells: write cells: [[x, y], ...]" : "write pose: {position_m: [x, y]}");
    }
    if (e.action != ScheduleAction::Jump) {
      if (f.has(used)) {
        r_.fail(f.key_node(used), f.path(used), "only a jump takes a " + used, "remove it or write action: jump");
      }
    } else if (cell_body) {
      e.cells = read_chain(f.need("cells", "[[x, y], ...]"), ip + ".cells", s);
      const std::size_t length = kind.cells(o).size();
      if (e.cells.size() != length) {
        r_.fail(*f.get("cells"), ip + ".cells",
                "has " + std::to_string(e.cells.size()) + " cells, the " + kind.name + " has " + std::to_string(length),
                a_kind + " keeps its length");
      }
    } else {
      e.pose = read_pose(f.need("pose", "{position_m: [x, y]}"), ip + ".pose", true);
    }
    o.schedule.push_back(std::move(e));
  }
  std::stable_sort(o.schedule.begin(), o.schedule.end(),
                   [](const ScheduleSpec& a, const ScheduleSpec& b) { return a.step < b.step; });
}

}  // namespace dmiasim::load

// The ranges a kind's keys use, from the loader's own limits (load/internal.h).
namespace dmiasim {

namespace key_range {
KeyRange position_m() { return load::key_range_of(load::kPositionRange); }
KeyRange velocity_mps() { return load::key_range_of(load::kVelocityRange); }
KeyRange speed_mps() { return load::key_range_of(load::kSpeedRange); }
KeyRange angle_deg() { return load::key_range_of(load::kAngleRange); }
KeyRange probability() { return load::key_range_of(load::kProbability); }
KeyRange non_negative() { return load::key_range_of(load::kNonNegative); }
KeyRange friction() { return load::key_range_of(load::kFrictionRange); }
KeyRange density_kgpm2() { return load::key_range_of(load::kDensityRange); }
}  // namespace key_range

std::string key_number_text(double v) { return load::fmt_double(v); }

}  // namespace dmiasim

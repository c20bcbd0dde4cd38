// The `waypoints` kind: a kinematic body whose origin runs along a polyline at a constant speed,
// around it (loop), back and forth (pingpong) or once to its end. A scheduled jump shifts the
// whole polyline with the body.
#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "scenario/spec.h"

namespace dmiasim {
namespace {

const std::vector<std::string> kModeNames = {"loop", "pingpong", "once"};  // WaypointMode's order

// Arc-length position along a waypoint polyline at distance s_m from the start.
Vec2 along(const std::vector<Vec2>& pts, bool closed, double s_m) {
  const std::size_t n = pts.size();
  const std::size_t segments = closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec2& a = pts[i];
    const Vec2& b = pts[(i + 1) % n];
    const double len_m = (b - a).norm();
    if (s_m <= len_m) return len_m > 0 ? Vec2(a + (b - a) * (s_m / len_m)) : a;
    s_m -= len_m;
  }
  return closed ? pts.front() : pts.back();
}

double polyline_length_m(const std::vector<Vec2>& pts, bool closed) {
  double len_m = 0;
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i + 1 < n; ++i) len_m += (pts[i + 1] - pts[i]).norm();
  if (closed && n > 1) len_m += (pts.front() - pts.back()).norm();
  return len_m;
}

// Where the polyline puts the origin at step k, without the shift of a jump.
Vec2 waypoint_position(const WaypointsSpec& w, long k, double dt_s) {
  const std::vector<Vec2>& pts = w.points_m;
  if (pts.size() < 2 || w.speed_mps <= 0) return pts.front();
  const double s_m = w.speed_mps * static_cast<double>(k) * dt_s;
  switch (w.mode) {
    case WaypointMode::Loop: {
      const double len_m = polyline_length_m(pts, true);
      return len_m > 0 ? along(pts, true, std::fmod(s_m, len_m)) : pts.front();
    }
    case WaypointMode::PingPong: {
      const double len_m = polyline_length_m(pts, false);
      if (len_m <= 0) return pts.front();
      double t_m = std::fmod(s_m, 2 * len_m);
      if (t_m > len_m) t_m = 2 * len_m - t_m;
      return along(pts, false, t_m);
    }
    case WaypointMode::Once: return along(pts, false, std::min(s_m, polyline_length_m(pts, false)));
  }
  return pts.front();
}

}  // namespace

ObstacleKind waypoints_kind() {
  ObstacleKind k;
  k.name = "waypoints";
  k.body = BodyModel::Kinematic;
  k.keys = {"shape", "pose", "waypoints"};
  k.read = [](const KindKeys& f, ObstacleSpec& o) {
    const std::string hint = "{points_m: [[x, y], ...], speed_mps: 1}";
    f.require("waypoints", hint);
    const auto w = f.map("waypoints", {"points_m", "speed_mps", "mode"}, hint);
    w->require("points_m", "[[x, y], ...]");
    o.waypoints.points_m = w->points("points_m", "points", 1, key_range::position_m());
    if (w->has("speed_mps")) o.waypoints.speed_mps = w->number("speed_mps", key_range::speed_mps());
    if (w->has("mode")) o.waypoints.mode = static_cast<WaypointMode>(w->choice("mode", kModeNames, "mode"));
    if (!f.has("pose")) o.pose.position_m = o.waypoints.points_m.front();
  };
  k.write = [](const ObstacleSpec& o, nlohmann::json& out) {
    nlohmann::json pts = nlohmann::json::array();
    for (const Vec2& v : o.waypoints.points_m) pts.push_back(nlohmann::json::array({v.x(), v.y()}));
    out["waypoints"] = {{"points_m", pts},
                        {"speed_mps", o.waypoints.speed_mps},
                        {"mode", kModeNames[static_cast<std::size_t>(o.waypoints.mode)]}};
  };
  // The body starts on the first point, whatever pose the file gives.
  k.compile = [](ObstacleSpec& o, const std::string& key) {
    if (o.waypoints.points_m.empty())
      throw InputError(o.loc, key + ".waypoints.points_m", "a waypoint mover needs at least one point",
                       "list the points the body's origin passes through");
    o.pose.position_m = o.waypoints.points_m.front();
  };
  k.law = [](const ObstacleSpec& o, const KinematicAnchor& a, long step, double dt_s) {
    return KinematicPose{waypoint_position(o.waypoints, step, dt_s) + a.offset_m, a.angle_rad};
  };
  k.jumped = [](const ObstacleSpec& o, KinematicAnchor& a, long step, double dt_s) {
    a.offset_m = a.position_m - waypoint_position(o.waypoints, step, dt_s);
  };
  k.colour = {230, 100, 0, 255};
  return k;
}

}  // namespace dmiasim

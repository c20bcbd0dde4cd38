// The `velocity` kind: a kinematic body at a constant linear and angular velocity from its pose
// (or from where a scheduled jump put it).
#include <numbers>

#include <nlohmann/json.hpp>

#include "scenario/spec.h"

namespace dmiasim {

ObstacleKind velocity_kind() {
  ObstacleKind k;
  k.name = "velocity";
  k.body = BodyModel::Kinematic;
  k.keys = {"shape", "pose", "velocity_mps", "angular_velocity_dps"};
  k.read = [](const KindKeys& f, ObstacleSpec& o) {
    if (f.has("velocity_mps")) o.velocity_mps = f.vec2("velocity_mps", key_range::velocity_mps());
    if (f.has("angular_velocity_dps"))
      o.angular_velocity_dps = f.number("angular_velocity_dps", key_range::angle_deg());
  };
  k.write = [](const ObstacleSpec& o, nlohmann::json& out) {
    out["velocity_mps"] = nlohmann::json::array({o.velocity_mps.x(), o.velocity_mps.y()});
    out["angular_velocity_dps"] = o.angular_velocity_dps;
  };
  k.law = [](const ObstacleSpec& o, const KinematicAnchor& a, long step, double dt_s) {
    const double t_s = static_cast<double>(step - a.step) * dt_s;
    const double w_radps = o.angular_velocity_dps * std::numbers::pi / 180.0;
    return KinematicPose{a.position_m + o.velocity_mps * t_s, a.angle_rad + w_radps * t_s};
  };
  k.colour = {230, 100, 0, 255};
  return k;
}

}  // namespace dmiasim

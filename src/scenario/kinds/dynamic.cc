// The `dynamic` kind: a Box2D dynamic body that starts at a velocity and bounces off the walls,
// the map and the other bodies with its material (restitution 1 = a perfectly elastic bounce).
#include <nlohmann/json.hpp>

#include "scenario/spec.h"

namespace dmiasim {

ObstacleKind dynamic_kind() {
  ObstacleKind k;
  k.name = "dynamic";
  k.body = BodyModel::Dynamic;
  k.keys = {"shape", "pose", "dynamic"};
  k.read = [](const KindKeys& f, ObstacleSpec& o) {
    if (!f.has("dynamic")) return;
    const auto d =
        f.map("dynamic", {"velocity_mps", "angular_velocity_dps", "restitution", "friction", "density_kgpm2"}, "");
    DynamicSpec& s = o.dynamic;
    if (d->has("velocity_mps")) s.velocity_mps = d->vec2("velocity_mps", key_range::velocity_mps());
    if (d->has("angular_velocity_dps"))
      s.angular_velocity_dps = d->number("angular_velocity_dps", key_range::angle_deg());
    if (d->has("restitution")) s.restitution = d->number("restitution", key_range::probability());
    if (d->has("friction")) s.friction = d->number("friction", key_range::friction());
    if (d->has("density_kgpm2")) s.density_kgpm2 = d->number("density_kgpm2", key_range::density_kgpm2());
  };
  k.write = [](const ObstacleSpec& o, nlohmann::json& out) {
    const DynamicSpec& s = o.dynamic;
    out["dynamic"] = {{"velocity_mps", nlohmann::json::array({s.velocity_mps.x(), s.velocity_mps.y()})},
                      {"angular_velocity_dps", s.angular_velocity_dps},
                      {"restitution", s.restitution},
                      {"friction", s.friction},
                      {"density_kgpm2", s.density_kgpm2}};
  };
  k.material = [](const ObstacleSpec& o) {
    const DynamicSpec& s = o.dynamic;
    return BodyMaterial{s.velocity_mps, s.angular_velocity_dps, s.density_kgpm2, s.friction, s.restitution};
  };
  k.colour = {150, 50, 200, 255};
  return k;
}

}  // namespace dmiasim

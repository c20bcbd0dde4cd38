// The `static` kind: a body of its shape that never moves by itself. Present from the start and
// never scheduled, it is burnt into the static map (model/model.h, ObstacleModel::fixed); a
// schedule may still make it appear, disappear or jump.
#include "scenario/spec.h"

namespace dmiasim {

ObstacleKind static_kind() {
  ObstacleKind k;
  k.name = "static";
  k.body = BodyModel::Static;
  k.keys = {"shape", "pose"};
  k.colour = {110, 110, 110, 255};
  return k;
}

}  // namespace dmiasim

// The `expect` section: the bounds a run is checked against.
#include "scenario/load/internal.h"

#include <limits>

namespace dmiasim::load {

void Loader::read_expect(const YAML::Node& n, ExpectSpec& e) {
  e.loc = r_.loc(n);
  if (n.IsNull()) return;
  Fields f(r_, n, "expect", {"outcome", "collisions_max", "replans_min", "replans_max", "f_max", "steps_max",
                                     "fallbacks_max", "infeasible_max", "danger_replans_min"});
  const long long big = std::numeric_limits<long>::max();
  if (auto v = f.get("outcome")) e.outcome = kOutcomeNames[read_enum(r_, *v, "expect.outcome", kOutcomeNames, "outcome")];
  if (auto v = f.get("collisions_max")) e.collisions_max = static_cast<long>(read_int(r_, *v, "expect.collisions_max", 0, big));
  if (auto v = f.get("replans_min")) e.replans_min = static_cast<long>(read_int(r_, *v, "expect.replans_min", 0, big));
  if (auto v = f.get("replans_max")) e.replans_max = static_cast<long>(read_int(r_, *v, "expect.replans_max", 0, big));
  if (auto v = f.get("f_max")) e.f_max = read_number(r_, *v, "expect.f_max", kNonNegative);
  if (auto v = f.get("steps_max")) e.steps_max = static_cast<long>(read_int(r_, *v, "expect.steps_max", 0, big));
  // The counted fallbacks, infeasible events and danger replans.
  if (auto v = f.get("fallbacks_max")) e.fallbacks_max = static_cast<long>(read_int(r_, *v, "expect.fallbacks_max", 0, big));
  if (auto v = f.get("infeasible_max")) e.infeasible_max = static_cast<long>(read_int(r_, *v, "expect.infeasible_max", 0, big));
  if (auto v = f.get("danger_replans_min")) {
    e.danger_replans_min = static_cast<long>(read_int(r_, *v, "expect.danger_replans_min", 0, big));
  }
  if (e.replans_min && e.replans_max && *e.replans_max < *e.replans_min) {
    r_.fail(*f.get("replans_max"), "expect.replans_max", "is below replans_min (" + std::to_string(*e.replans_min) + ")",
            "allowed: replans_max >= replans_min");
  }
}

}  // namespace dmiasim::load

// The `cost` section: connectivity, metric and the weights of F.
#include "scenario/load/internal.h"

namespace dmiasim::load {

void Loader::read_cost(const YAML::Node& n, CostModel& c) {
  Fields f(r_, n, "cost", {"connectivity", "metric", "w_distance", "w_turn", "w_clearance"});
  if (auto v = f.get("connectivity")) {
    const long long k = read_int(r_, *v, "cost.connectivity", 0, 1000);
    if (k != 4 && k != 8) r_.fail(*v, "cost.connectivity", "got " + v->Scalar(), "allowed: 4 or 8");
    c.connectivity = k == 4 ? Connectivity::Four : Connectivity::Eight;
  }
  if (auto v = f.get("metric")) c.metric = read_enum(r_, *v, "cost.metric", kMetricNames, "metric") == 0 ? Metric::Unit : Metric::Octile;
  if (auto v = f.get("w_distance")) c.weights.distance = read_number(r_, *v, "cost.w_distance", kNonNegative);
  if (auto v = f.get("w_turn")) c.weights.turn = read_number(r_, *v, "cost.w_turn", kNonNegative);
  if (auto v = f.get("w_clearance")) c.weights.clearance = read_number(r_, *v, "cost.w_clearance", kNonNegative);
}

}  // namespace dmiasim::load

// The `planner` section: the algorithm and the clonal planners' parameters (dmia-repair, the
// hybrid, reads planner.dmia with its own operator, widening and fallback).
#include <charconv>
#include <string>
#include <system_error>

#include "scenario/load/internal.h"

namespace dmiasim::load {

void Loader::read_clonal(const Fields& f, const std::string& p, ClonalParams& c) {
  auto i32 = [&](const char* key, int& field, long long lo, long long hi) {
    if (auto v = f.get(key)) field = read_int32(r_, *v, join_path(p, key), lo, hi);
  };
  auto num = [&](const char* key, double& field, const NumRange& range) {
    if (auto v = f.get(key)) field = read_number(r_, *v, join_path(p, key), range);
  };
  i32("clones", c.clones, 1, kMaxPopulation);
  i32("population", c.population, 1, kMaxPopulation);
  i32("selected", c.selected, 1, kMaxPopulation);
  num("clonal_rate", c.clonal_rate, kProbability);
  num("mutation_rate", c.mutation_rate, kProbability);
  num("crossover_rate", c.crossover_rate, kProbability);
  i32("stall_generations", c.stall_generations, 1, kMaxGenerations);
  i32("max_generations", c.max_generations, 1, kMaxGenerations);
  num("budget_ms", c.budget_ms, kBudgetRange);
  num("infeasible_penalty", c.infeasible_penalty, kFRange);
  // The named parts (src/planner/clonal/README.md): the operator, the fallback, the widening.
  if (auto v = f.get("mutation")) {
    c.mutation = static_cast<MutationOperator>(read_enum(r_, *v, join_path(p, "mutation"), kMutationNames, "mutation operator"));
  }
  if (auto v = f.get("fallback")) {
    c.fallback = static_cast<ClonalFallback>(read_enum(r_, *v, join_path(p, "fallback"), kFallbackNames, "fallback"));
  }
  if (auto v = f.get("widen")) {
    c.widen = static_cast<RadiusWidening>(read_enum(r_, *v, join_path(p, "widen"), kWidenNames, "widening rule"));
  }
  if (auto v = f.get("stretch")) {
    c.stretch = static_cast<StretchRule>(read_enum(r_, *v, join_path(p, "stretch"), kStretchNames, "stretch rule"));
  }
  if (auto v = f.get("initial")) {
    c.initial = static_cast<InitialPath>(read_enum(r_, *v, join_path(p, "initial"), kInitialNames, "initial path"));
  }
  if (auto v = f.get("memory")) {
    c.memory = static_cast<MemoryRule>(read_enum(r_, *v, join_path(p, "memory"), kMemoryNames, "memory rule"));
  }
}

void Loader::read_planner(const YAML::Node& n, PlannerSpec& pl) {
  Fields f(r_, n, "planner", {"algorithm", "dmia", "ais"});
  pl.loc = r_.loc(n);
  if (auto v = f.get("algorithm")) pl.algorithm = kPlannerNames[read_enum(r_, *v, "planner.algorithm", kPlannerNames, "planner")];
  if (auto v = f.get("dmia")) {
    std::vector<std::string> keys = kClonalKeys;
    keys.insert(keys.end(), {"danger_radius", "max_radius", "splice_radius", "confine"});
    Fields d(r_, *v, "planner.dmia", keys);
    read_clonal(d, "planner.dmia", pl.dmia);
    if (auto x = d.get("confine")) {
      pl.dmia.confine = static_cast<DangerConfinement>(
          read_enum(r_, *x, "planner.dmia.confine", kConfineNames, "danger confinement"));
    }
    if (auto x = d.get("danger_radius")) pl.dmia.danger_radius = read_int32(r_, *x, "planner.dmia.danger_radius", 1, kMaxSide);
    if (auto x = d.get("max_radius")) pl.dmia.max_radius = read_int32(r_, *x, "planner.dmia.max_radius", 1, kMaxSide);
    if (pl.dmia.max_radius < pl.dmia.danger_radius) {
      const YAML::Node at = d.get("max_radius") ? *d.get("max_radius") : *d.get("danger_radius");
      r_.fail(at, d.get("max_radius") ? "planner.dmia.max_radius" : "planner.dmia.danger_radius",
              "max_radius " + std::to_string(pl.dmia.max_radius) + " is below danger_radius " +
                  std::to_string(pl.dmia.danger_radius),
              "allowed: max_radius >= danger_radius");
    }
    // The hybrid's widening ceiling: `auto` (kept as 0) or a radius no smaller than R. One
    // message names both forms, whatever was wrong.
    if (auto x = d.get("splice_radius")) {
      const std::string path = "planner.dmia.splice_radius";
      const std::string allowed = "allowed: auto, or an integer from danger_radius (" +
                                  std::to_string(pl.dmia.danger_radius) + ") to " + std::to_string(kMaxSide);
      if (!x->IsScalar()) r_.fail(*x, path, "expected auto or an integer, got " + describe(*x), allowed);
      const std::string& t = x->Scalar();
      if (t == "auto") {  // quoted or not, as names are
        pl.dmia.splice_radius = 0;
      } else {
        long long value = 0;
        const char* first = t.data() + (!t.empty() && t[0] == '+' ? 1 : 0);  // +8 reads as 8, as elsewhere
        const auto res = std::from_chars(first, t.data() + t.size(), value);
        if (is_quoted(*x) || t.empty() || res.ec == std::errc::invalid_argument || res.ptr != t.data() + t.size()) {
          r_.fail(*x, path, "expected auto or an integer, got " + describe(*x), allowed);
        }
        if (res.ec == std::errc::result_out_of_range || value > kMaxSide) r_.fail(*x, path, "got " + t + " (too large)", allowed);
        if (value < pl.dmia.danger_radius) {
          r_.fail(*x, path, "splice_radius " + t + " is below danger_radius " + std::to_string(pl.dmia.danger_radius),
                  allowed);
        }
        pl.dmia.splice_radius = static_cast<int>(value);
      }
    }
  }
  if (auto v = f.get("ais")) {
    Fields a(r_, *v, "planner.ais", kClonalKeys);
    read_clonal(a, "planner.ais", pl.ais);
  }
}

}  // namespace dmiasim::load

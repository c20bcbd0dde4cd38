// The `planner` section: the algorithm and the clonal planners' parameters (dmia-repair, the
// hybrid, reads planner.dmia with its own operator, widening and fallback).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

#include "scenario/load/internal.h"

namespace dmiasim::load {

namespace {

/// A YAML node as JSON, scalars typed as YAML reads them (a quoted scalar stays a string).
nlohmann::json raw_json(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return nullptr;
  if (n.IsSequence()) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& e : n) a.push_back(raw_json(e));
    return a;
  }
  if (n.IsMap()) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& kv : n) o[kv.first.Scalar()] = raw_json(kv.second);
    return o;
  }
  const std::string& t = n.Scalar();
  if (is_quoted(n)) return t;
  if (t == "true" || t == "True" || t == "TRUE") return true;
  if (t == "false" || t == "False" || t == "FALSE") return false;
  long long i = 0;
  const auto ri = std::from_chars(t.data(), t.data() + t.size(), i);
  if (ri.ec == std::errc{} && ri.ptr == t.data() + t.size()) return i;
  double d = 0.0;
  const auto rd = std::from_chars(t.data(), t.data() + t.size(), d);
  if (rd.ec == std::errc{} && rd.ptr == t.data() + t.size() && std::isfinite(d)) return d;
  return t;
}

}  // namespace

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
  std::vector<std::string> keys = {"algorithm", "dmia", "ais"};
  std::vector<std::string> names = kPlannerNames;
  for (const std::string& name : registered_planners_) {
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    names.push_back(name);
    if (std::find(keys.begin(), keys.end(), name) == keys.end()) keys.push_back(name);
  }
  Fields f(r_, n, "planner", keys);
  pl.loc = r_.loc(n);
  if (auto v = f.get("algorithm")) pl.algorithm = names[read_enum(r_, *v, "planner.algorithm", names, "planner")];
  for (const std::string& name : registered_planners_) {
    if (name == "algorithm" || name == "dmia" || name == "ais") continue;
    if (auto v = f.get(name)) pl.sections[name] = PlannerSection{raw_json(*v).dump(), r_.loc(*v)};
  }
  if (auto v = f.get("dmia")) {
    std::vector<std::string> dmia_keys = kClonalKeys;
    dmia_keys.insert(dmia_keys.end(), {"danger_radius", "max_radius", "splice_radius", "confine"});
    Fields d(r_, *v, "planner.dmia", dmia_keys);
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

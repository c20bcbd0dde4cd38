// The `planner` section: the algorithm, the built-in planners' own sections (each read and checked
// by the schema its registry entry states, core/params.h) and the registered planners' sections
// (kept raw). The loader knows no planner by name: the registry hands it a PlannerCatalog.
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

ParamSection Loader::read_params(const SectionSchema& schema, const YAML::Node& n, const std::string& p) {
  const Fields f(r_, n, p, schema.allowed_keys());
  ParamSection out = schema.defaults(r_.loc(n));
  std::map<std::string, YAML::Node> nodes;  // the given keys' values, for messages about two keys
  for (const ParamKey& k : schema.keys) {
    const std::string path = join_path(p, k.name);
    const std::optional<YAML::Node> v = f.get(k.name);
    if (v) {
      nodes[k.name] = *v;
      out.given[k.name] = r_.loc(*v);
      switch (k.type) {
        case ParamType::Int:
          out.values[k.name] = static_cast<long long>(read_int32(r_, *v, path, k.int_lo, k.int_hi));
          break;
        case ParamType::Number:
          out.values[k.name] = read_number(r_, *v, path, NumRange{k.lo, k.hi, false, false});
          break;
        case ParamType::Name: out.values[k.name] = k.names[read_enum(r_, *v, path, k.names, k.noun)]; break;
        case ParamType::IntOrAuto: {
          // `auto` (kept as the name) or an integer; one message names both forms, whatever was wrong.
          const long long lo = k.at_least.empty() ? k.int_lo : out.integer(k.at_least);
          const std::string allowed = "allowed: auto, or an integer from " +
                                      (k.at_least.empty() ? std::string() : k.at_least + " (") + std::to_string(lo) +
                                      (k.at_least.empty() ? "" : ")") + " to " + std::to_string(k.int_hi);
          if (!v->IsScalar()) r_.fail(*v, path, "expected auto or an integer, got " + describe(*v), allowed);
          const std::string& t = v->Scalar();
          if (t == "auto") {  // quoted or not, as names are
            out.values[k.name] = std::string("auto");
            break;
          }
          long long value = 0;
          const char* first = t.data() + (!t.empty() && t[0] == '+' ? 1 : 0);  // +8 reads as 8, as elsewhere
          const auto res = std::from_chars(first, t.data() + t.size(), value);
          if (is_quoted(*v) || t.empty() || res.ec == std::errc::invalid_argument || res.ptr != t.data() + t.size()) {
            r_.fail(*v, path, "expected auto or an integer, got " + describe(*v), allowed);
          }
          if (res.ec == std::errc::result_out_of_range || value > k.int_hi)
            r_.fail(*v, path, "got " + t + " (too large)", allowed);
          if (value < lo) {
            r_.fail(*v, path,
                    k.name + " " + t + " is below " + (k.at_least.empty() ? std::string("the minimum") : k.at_least) +
                        " " + std::to_string(lo),
                    allowed);
          }
          out.values[k.name] = value;
          break;
        }
      }
    }
    // An integer that may not be below another key of the section (read before it): checked
    // whether or not either was written, at this key if it was, else at the other.
    if (k.type == ParamType::Int && !k.at_least.empty()) {
      const long long mine = out.integer(k.name), floor = out.integer(k.at_least);
      if (mine < floor) {
        const auto at = v ? nodes.find(k.name) : nodes.find(k.at_least);
        const std::string at_path = join_path(p, v ? k.name : k.at_least);
        const std::string problem =
            k.name + " " + std::to_string(mine) + " is below " + k.at_least + " " + std::to_string(floor);
        const std::string fix = "allowed: " + k.name + " >= " + k.at_least;
        if (at == nodes.end()) r_.fail_at(out.loc, at_path, problem, fix);
        r_.fail(at->second, at_path, problem, fix);
      }
    }
  }
  return out;
}

void Loader::read_planner(const std::optional<YAML::Node>& node, PlannerSpec& pl) {
  pl.algorithm = planners_.default_name;
  if (!node) {
    for (const SectionSchema& s : planners_.sections) pl.params[s.name] = s.defaults({r_.file(), 0, 0});
    return;
  }
  const YAML::Node& n = *node;
  std::vector<std::string> keys = {"algorithm"};
  for (const SectionSchema& s : planners_.sections) keys.push_back(s.name);
  std::vector<std::string> names = planners_.names;
  for (const std::string& name : planners_.raw) {
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    names.push_back(name);
    if (std::find(keys.begin(), keys.end(), name) == keys.end()) keys.push_back(name);
  }
  Fields f(r_, n, "planner", keys);
  pl.loc = r_.loc(n);
  if (auto v = f.get("algorithm")) pl.algorithm = names[read_enum(r_, *v, "planner.algorithm", names, "planner")];
  for (const std::string& name : planners_.raw) {
    const bool checked = std::any_of(planners_.sections.begin(), planners_.sections.end(),
                                     [&](const SectionSchema& s) { return s.name == name; });
    if (name == "algorithm" || checked) continue;
    if (auto v = f.get(name)) pl.sections[name] = PlannerSection{raw_json(*v).dump(), r_.loc(*v)};
  }
  for (const SectionSchema& s : planners_.sections) {
    if (auto v = f.get(s.name)) {
      pl.params[s.name] = read_params(s, *v, join_path("planner", s.name));
    } else {
      pl.params[s.name] = s.defaults({r_.file(), 0, 0});
    }
  }
}

}  // namespace dmiasim::load

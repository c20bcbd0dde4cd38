#include "planner/factory.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "cost/cost.h"
#include "planner/astar/astar.h"
#if __has_include("planner/dstar_lite/dstar_lite.h")
#include "planner/dstar_lite/dstar_lite.h"
#define DMIASIM_HAVE_DSTAR 1
#endif
#if __has_include("planner/clonal/dmia.h") && __has_include("planner/clonal/ais.h")
#include "planner/clonal/ais.h"
#include "planner/clonal/dmia.h"
#include "planner/clonal/dmia_repair.h"
#define DMIASIM_HAVE_CLONAL 1
#endif

namespace dmiasim {

namespace {

Termination clonal_termination(const ClonalParams& c) {
  Termination t;
  if (c.budget_ms > 0.0) t.budget_ms = c.budget_ms;
  t.max_iterations = c.max_generations;
  return t;
}

/// A checked section of the spec, null when it is not there (a spec built in code).
const ParamSection* section_of(const PlannerSpec& s, const std::string& name) {
  const auto it = s.params.find(name);
  return it == s.params.end() ? nullptr : &it->second;
}

/// The built-in planners, in the order the CLI lists them: one entry each, the only place in
/// dmiasim outside a planner's own folder that names it. The first is the default planner.
const std::vector<PlannerInfo>& builtin_entries() {
  static const std::vector<PlannerInfo> entries = [] {
    std::vector<PlannerInfo> e;
#ifdef DMIASIM_HAVE_CLONAL
    const auto dmia = [](const PlannerSpec& s) { return dmia_params(section_of(s, "dmia")); };
    const auto ais = [](const PlannerSpec& s) { return ais_params(section_of(s, "ais")); };
    e.push_back({.name = "dmia",
                 .reads = {"planner.dmia"},
                 .ignores = {"planner.dmia.splice_radius"},  // the hybrid's alone
                 .termination = [dmia](const PlannerSpec& s) { return clonal_termination(dmia(s)); },
                 .make = [dmia](const PlannerSpec& s, std::uint64_t seed) -> std::unique_ptr<Planner> {
                   return std::make_unique<DmiaPlanner>(dmia(s), seed);
                 },
                 .section = dmia_schema(),
                 // R lives in planner.dmia; the loop's danger check reads it for every planner.
                 .danger_radius = [dmia](const PlannerSpec& s) { return dmia(s).danger_radius; },
                 .draws_danger_area = true,
                 .message_rank = 2});
    // The hybrid reads planner.dmia (R, population, ...) with its own operator, widening, fallback.
    e.push_back({.name = "dmia-repair",
                 .reads = {"planner.dmia"},
                 .note = "dmia-repair is a hybrid, not the paper's DMIA-PP: its first plan is one exact A* search, "
                         "its danger mutation joins the cut points by an exact local A* repair, each replan then "
                         "splices the best detour through danger areas of 2R, 4R, ... up to splice_radius (auto: a "
                         "quarter of the lattice, at least max_radius) by one local A* each, and it may fall back to "
                         "a global search",
                 .termination = [dmia](const PlannerSpec& s) { return clonal_termination(dmia(s)); },
                 .make = [dmia](const PlannerSpec& s, std::uint64_t seed) -> std::unique_ptr<Planner> {
                   return std::make_unique<DmiaRepairPlanner>(dmia(s), seed);
                 },
                 .draws_danger_area = true,
                 .message_rank = 3});
    // AIS-PP's R is DMIA-PP's (planner.dmia.danger_radius): the same operator, the same reach. Under
    // equal budgets it gets what DMIA-PP used, never less than one generation.
    e.push_back({.name = "ais",
                 .reads = {"planner.ais", "planner.dmia.danger_radius", "planner.dmia.max_radius"},
                 .termination = [ais](const PlannerSpec& s) { return clonal_termination(ais(s)); },
                 .make = [dmia, ais](const PlannerSpec& s, std::uint64_t seed) -> std::unique_ptr<Planner> {
                   const DmiaParams d = dmia(s);
                   return std::make_unique<AisPlanner>(ais(s), seed, d.danger_radius, d.max_radius);
                 },
                 .section = ais_schema(),
                 .budget_reference = "dmia",
                 .evaluation_floor = [ais](const PlannerSpec& s) { return evaluations_per_generation(ais(s)); },
                 .draws_danger_area = true,
                 .message_rank = 4});
#endif
    e.push_back({.name = "astar",
                 .reads_danger_radius = false,
                 .make = [](const PlannerSpec&, std::uint64_t) -> std::unique_ptr<Planner> {
                   return std::make_unique<AStarPlanner>();
                 },
                 .exact = true,
                 .message_rank = 0});
#ifdef DMIASIM_HAVE_DSTAR
    e.push_back({.name = "dstar-lite",
                 .reads_danger_radius = false,
                 .make = [](const PlannerSpec&, std::uint64_t) -> std::unique_ptr<Planner> {
                   return std::make_unique<DStarLitePlanner>();
                 },
                 .exact = true,
                 .incremental = true,
                 .message_rank = 1});
#endif
    return e;
  }();
  return entries;
}

/// An empty name is the default planner's (PlannerSpec::algorithm of a spec built in code).
const PlannerInfo* find_builtin(const std::string& name) {
  if (name.empty()) return builtin_entries().empty() ? nullptr : &builtin_entries().front();
  for (const PlannerInfo& e : builtin_entries()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

bool is_builtin(const std::string& name) { return !name.empty() && find_builtin(name) != nullptr; }

/// The run-time registry. Never destroyed: a factory may hold objects of an embedding runtime
/// (a Python planner) that must not be released after that runtime has shut down; the Python
/// module unregisters its planners at interpreter exit.
struct Registry {
  std::mutex mutex;
  std::vector<std::shared_ptr<const PlannerInfo>> entries;
};

Registry& registry() {
  static Registry* r = new Registry;  // intentionally leaked (see above)
  return *r;
}

std::shared_ptr<const PlannerInfo> find_registered(const std::string& name) {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& e : r.entries) {
    if (e->name == name) return e;
  }
  return nullptr;
}

/// `key` is `section` or lies under it (a dotted key or an indexed one).
bool under(const std::string& key, const std::string& section) {
  return key == section || key.rfind(section + ".", 0) == 0 || key.rfind(section + "[", 0) == 0;
}

/// Scores a registered planner's answer as a built-in one is scored, and refuses to drive an
/// invalid path (see register_planner).
class CheckedPlanner final : public Planner {
 public:
  CheckedPlanner(std::string name, std::unique_ptr<Planner> inner) : name_(std::move(name)), inner_(std::move(inner)) {}
  std::string_view name() const override { return name_; }
  void reset() override { inner_->reset(); }

  PlanResult solve(const PlanRequest& request) override {
    // The contract's answers come from here, as a built-in planner's do: bad ends and start ==
    // goal never reach the registered planner.
    if (auto trivial = answer_trivial_request(request)) return *std::move(trivial);
    PlanResult r = inner_->solve(request);
    if (!has_path(r.status) && r.status != PlanStatus::Infeasible) {
      r.cost = {};
      return r;
    }
    r.cost = evaluate(*request.cost, *request.lattice, r.path);
    if (has_path(r.status)) {
      const bool ends = !r.path.empty() && r.path.front() == request.start && r.path.back() == request.goal;
      if (!ends || check_path(*request.cost, *request.lattice, r.path) != PathCheck::Ok) r.status = PlanStatus::Infeasible;
    }
    return r;
  }

 private:
  std::string name_;
  std::unique_ptr<Planner> inner_;
};

bool valid_name(const std::string& name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.';
  });
}

}  // namespace

std::vector<std::string> planner_names() {
  std::vector<std::string> names;
  for (const PlannerInfo& e : builtin_entries()) names.push_back(e.name);
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& e : r.entries) names.push_back(e->name);
  return names;
}

std::optional<PlannerInfo> planner_info(const std::string& name) {
  if (const PlannerInfo* b = find_builtin(name)) return *b;
  if (const auto e = find_registered(name)) return *e;
  return std::nullopt;
}

bool planner_reads_key(const std::string& algorithm, const std::string& key) {
  if (!under(key, "planner") || under(key, "planner.algorithm")) return true;
  const std::optional<PlannerInfo> info = planner_info(algorithm);
  if (!info) return false;
  const auto in = [&](const std::vector<std::string>& sections) {
    return std::any_of(sections.begin(), sections.end(), [&](const std::string& s) { return under(key, s); });
  };
  return in(info->reads) && !in(info->ignores);
}

Termination planner_termination(const std::string& algorithm, const PlannerSpec& spec) {
  if (const PlannerInfo* b = find_builtin(algorithm); b != nullptr && b->termination) return b->termination(spec);
  if (const auto e = find_registered(algorithm); e != nullptr && e->termination) return e->termination(spec);
  return Termination{};
}

std::string default_planner_name() {
  return builtin_entries().empty() ? std::string() : builtin_entries().front().name;
}

std::vector<std::string> exact_planner_names() {
  std::vector<std::string> out;
  for (const std::string& name : planner_names()) {
    if (const std::optional<PlannerInfo> info = planner_info(name); info && info->exact) out.push_back(name);
  }
  return out;
}

namespace {

/// The sections the loader checks by schema: the built-in ones, then the registered planners'
/// that state one, in registration order.
std::vector<SectionSchema> all_sections() {
  std::vector<SectionSchema> out;
  for (const PlannerInfo& e : builtin_entries()) {
    if (e.section) out.push_back(*e.section);
  }
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& e : r.entries) {
    if (e->section) out.push_back(*e->section);
  }
  return out;
}

/// A registered planner's schema must be one the loader can apply: the section is named after the
/// planner, its keys are distinct and not empty, each default is of the key's type and in its range.
void check_registered_schema(const std::string& name, const SectionSchema& schema) {
  const std::string who = "planner '" + name + "': its section schema";
  if (schema.name != name) {
    throw std::invalid_argument(who + " is named '" + schema.name + "'; a planner's section is planner." + name);
  }
  std::vector<std::string> seen;
  for (const ParamKey& k : schema.keys) {
    const std::string key = who + ": key '" + k.name + "'";
    if (k.name.empty() || k.name.find_first_of(".[] ") != std::string::npos) {
      throw std::invalid_argument(who + ": a key name must be a plain, non-empty name (got '" + k.name + "')");
    }
    if (std::find(seen.begin(), seen.end(), k.name) != seen.end()) throw std::invalid_argument(key + " is repeated");
    seen.push_back(k.name);
    const ParamValue& d = k.default_value;
    bool ok = false;
    switch (k.type) {
      case ParamType::Int:
        ok = k.int_lo <= k.int_hi && std::holds_alternative<long long>(d) && std::get<long long>(d) >= k.int_lo &&
             std::get<long long>(d) <= k.int_hi;
        break;
      case ParamType::IntOrAuto:
        ok = k.int_lo <= k.int_hi && ((std::holds_alternative<std::string>(d) && std::get<std::string>(d) == "auto") ||
                                      (std::holds_alternative<long long>(d) && std::get<long long>(d) >= k.int_lo &&
                                       std::get<long long>(d) <= k.int_hi));
        break;
      case ParamType::Number:
        ok = std::isfinite(k.lo) && std::isfinite(k.hi) && k.lo <= k.hi && std::holds_alternative<double>(d) &&
             std::get<double>(d) >= k.lo && std::get<double>(d) <= k.hi;
        break;
      case ParamType::Name:
        ok = !k.names.empty() && std::holds_alternative<std::string>(d) &&
             std::find(k.names.begin(), k.names.end(), std::get<std::string>(d)) != k.names.end();
        break;
    }
    if (!ok) throw std::invalid_argument(key + ": its default is not of its type or not in its range");
    if (!k.at_least.empty() && std::find(seen.begin(), seen.end(), k.at_least) == seen.end()) {
      throw std::invalid_argument(key + ": at_least names '" + k.at_least + "', which is not a key read before it");
    }
  }
}

}  // namespace

PlannerSpec complete_planner_spec(PlannerSpec spec) {
  if (spec.algorithm.empty()) spec.algorithm = default_planner_name();
  for (const SectionSchema& schema : all_sections()) {
    ParamSection& have = spec.params[schema.name];
    ParamSection full = schema.defaults(have.loc);
    for (auto& [key, value] : have.values) full.values[key] = std::move(value);
    full.given = std::move(have.given);
    have = std::move(full);
  }
  return spec;
}

ScenarioSpec complete_planner_spec(ScenarioSpec spec) {
  spec.planner = complete_planner_spec(std::move(spec.planner));
  return spec;
}

int scenario_danger_radius(const PlannerSpec& spec) {
  for (const PlannerInfo& e : builtin_entries()) {
    if (e.danger_radius) return e.danger_radius(spec);
  }
  return 0;
}

std::vector<std::pair<std::string, std::string>> budget_pairs() {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const std::string& name : planner_names()) {
    const std::optional<PlannerInfo> info = planner_info(name);
    if (info && !info->budget_reference.empty()) pairs.emplace_back(info->budget_reference, name);
  }
  return pairs;
}

long planner_evaluation_floor(const std::string& follower, const PlannerSpec& spec) {
  const std::optional<PlannerInfo> info = planner_info(follower);
  return info && info->evaluation_floor ? info->evaluation_floor(spec) : 1;
}

bool planner_draws_danger_area(const std::string& name) {
  if (const PlannerInfo* b = find_builtin(name))
    return !name.empty() && b->draws_danger_area;  // asked per frame: no copy
  const auto e = find_registered(name);
  return e != nullptr && e->draws_danger_area;
}

std::optional<SectionSchema> planner_section(const std::string& name) {
  const std::optional<PlannerInfo> info = planner_info(name);
  return info ? info->section : std::nullopt;
}

bool planner_reads_danger_radius(const std::string& name) {
  const std::optional<PlannerInfo> info = planner_info(name);
  return !info || info->reads_danger_radius;
}

std::string planner_note(const std::string& name) {
  const std::optional<PlannerInfo> info = planner_info(name);
  return info ? info->note : std::string();
}

std::unique_ptr<Planner> make_planner(const std::string& name, const PlannerSpec& spec, std::uint64_t seed) {
  if (const PlannerInfo* b = find_builtin(name)) return b->make(spec, seed);
  // Called outside the lock: a factory may take its time (or take an embedding runtime's lock).
  if (const auto e = find_registered(name)) {
    std::unique_ptr<Planner> inner = e->make(spec, seed);
    if (!inner) return nullptr;
    return std::make_unique<CheckedPlanner>(name, std::move(inner));
  }
  return nullptr;
}

void register_planner(const std::string& name, PlannerFactory factory) {
  PlannerInfo info;
  info.name = name;
  info.make = std::move(factory);
  register_planner(std::move(info));
}

void register_planner(PlannerInfo info) {
  const std::string& name = info.name;
  if (!valid_name(name)) {
    throw std::invalid_argument("planner name '" + name + "': use letters, digits, '-', '_' and '.' only");
  }
  if (is_builtin(name)) throw std::invalid_argument("planner name '" + name + "' is a built-in planner's");
  if (!info.make) throw std::invalid_argument("planner '" + name + "': the factory is empty");
  if (info.section) check_registered_schema(name, *info.section);
  if (info.reads.empty()) info.reads.push_back("planner." + name);
  auto entry = std::make_shared<const PlannerInfo>(std::move(info));
  Registry& r = registry();
  std::shared_ptr<const PlannerInfo> old;  // released outside the lock
  {
    const std::lock_guard<std::mutex> lock(r.mutex);
    for (auto& e : r.entries) {
      if (e->name == entry->name) {
        old = std::exchange(e, entry);
        return;
      }
    }
    r.entries.push_back(std::move(entry));
  }
}

bool unregister_planner(const std::string& name) {
  Registry& r = registry();
  std::shared_ptr<const PlannerInfo> old;  // released outside the lock
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (auto it = r.entries.begin(); it != r.entries.end(); ++it) {
    if ((*it)->name == name) {
      old = std::move(*it);
      r.entries.erase(it);
      return true;
    }
  }
  return false;
}

bool is_registered_planner(const std::string& name) { return find_registered(name) != nullptr; }

namespace {

/// The registered names: the loader lets them stand in `planner.algorithm` and keeps their sections.
std::vector<std::string> registered_names() {
  std::vector<std::string> names;
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& e : r.entries) names.push_back(e->name);
  return names;
}

}  // namespace

PlannerCatalog planner_catalog() {
  PlannerCatalog c;
  std::vector<const PlannerInfo*> ranked;
  for (const PlannerInfo& e : builtin_entries()) ranked.push_back(&e);
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const PlannerInfo* a, const PlannerInfo* b) { return a->message_rank < b->message_rank; });
  for (const PlannerInfo* e : ranked) c.names.push_back(e->name);
  c.sections = all_sections();
  c.default_name = default_planner_name();
  c.raw = registered_names();
  return c;
}

ScenarioSpec load_scenario_file_with_planners(const std::string& path, const Overrides& overrides) {
  return load_scenario_file(path, overrides, planner_catalog());
}

ScenarioSpec load_scenario_text_with_planners(std::string_view yaml, const std::string& file_name,
                                              const std::string& base_dir, const Overrides& overrides) {
  return load_scenario_text(yaml, file_name, base_dir, overrides, planner_catalog());
}

ScenarioSpec load_scenario_file(const std::string& path, const Overrides& overrides) {
  return load_scenario_file(path, overrides, planner_catalog());
}

ScenarioSpec load_scenario_text(std::string_view yaml, const std::string& file_name, const std::string& base_dir,
                                const Overrides& overrides) {
  return load_scenario_text(yaml, file_name, base_dir, overrides, planner_catalog());
}

}  // namespace dmiasim

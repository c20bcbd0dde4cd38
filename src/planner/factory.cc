#include "planner/factory.h"

#include <algorithm>
#include <mutex>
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

const std::vector<std::string>& builtin_names() {
  static const std::vector<std::string> names = {"dmia", "dmia-repair", "ais", "astar", "dstar-lite"};
  return names;
}

bool is_builtin(const std::string& name) {
  const auto& b = builtin_names();
  return std::find(b.begin(), b.end(), name) != b.end();
}

/// The run-time registry. Never destroyed: a factory may hold objects of an embedding runtime
/// (a Python planner) that must not be released after that runtime has shut down; the Python
/// module unregisters its planners at interpreter exit.
struct Registry {
  std::mutex mutex;
  std::vector<std::pair<std::string, std::shared_ptr<const PlannerFactory>>> entries;
};

Registry& registry() {
  static Registry* r = new Registry;  // intentionally leaked (see above)
  return *r;
}

std::shared_ptr<const PlannerFactory> find_factory(const std::string& name) {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& [n, f] : r.entries) {
    if (n == name) return f;
  }
  return nullptr;
}

/// Scores a registered planner's answer as a built-in one is scored, and refuses to drive an
/// invalid path (see register_planner).
class CheckedPlanner final : public Planner {
 public:
  CheckedPlanner(std::string name, std::unique_ptr<Planner> inner) : name_(std::move(name)), inner_(std::move(inner)) {}
  std::string_view name() const override { return name_; }
  void reset() override { inner_->reset(); }

  PlanResult solve(const PlanRequest& request) override {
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

/// Takes the `planner.algorithm` overrides out when the last one names a registered planner.
std::optional<std::string> take_registered_algorithm(Overrides& overrides) {
  std::optional<std::string> last;
  for (const auto& [k, v] : overrides) {
    if (k == "planner.algorithm") last = v;
  }
  if (!last || !is_registered_planner(*last)) return std::nullopt;
  std::erase_if(overrides, [](const auto& kv) { return kv.first == "planner.algorithm"; });
  return last;
}

}  // namespace

std::vector<std::string> planner_names() {
  std::vector<std::string> names = builtin_names();
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& e : r.entries) names.push_back(e.first);
  return names;
}

std::unique_ptr<Planner> make_planner(const std::string& name, const PlannerSpec& spec, std::uint64_t seed) {
  if (name == "astar") return std::make_unique<AStarPlanner>();
#ifdef DMIASIM_HAVE_DSTAR
  if (name == "dstar-lite") return std::make_unique<DStarLitePlanner>();
#endif
#ifdef DMIASIM_HAVE_CLONAL
  if (name == "dmia") return std::make_unique<DmiaPlanner>(spec.dmia, seed);
  // The hybrid reads planner.dmia (R, population, ...) with its own operator, widening, fallback.
  if (name == "dmia-repair") return std::make_unique<DmiaRepairPlanner>(spec.dmia, seed);
  // AIS-PP's R is DMIA-PP's (planner.dmia.danger_radius): the same operator, the same reach.
  if (name == "ais") {
    return std::make_unique<AisPlanner>(spec.ais, seed, spec.dmia.danger_radius, spec.dmia.max_radius);
  }
#endif
  if (is_builtin(name)) return nullptr;  // a built-in planner left out of this build
  // Called outside the lock: a factory may take its time (or take an embedding runtime's lock).
  if (const auto factory = find_factory(name)) {
    std::unique_ptr<Planner> inner = (*factory)(spec, seed);
    if (!inner) return nullptr;
    return std::make_unique<CheckedPlanner>(name, std::move(inner));
  }
  return nullptr;
}

void register_planner(const std::string& name, PlannerFactory factory) {
  if (!valid_name(name)) {
    throw std::invalid_argument("planner name '" + name + "': use letters, digits, '-', '_' and '.' only");
  }
  if (is_builtin(name)) throw std::invalid_argument("planner name '" + name + "' is a built-in planner's");
  if (!factory) throw std::invalid_argument("planner '" + name + "': the factory is empty");
  auto f = std::make_shared<const PlannerFactory>(std::move(factory));
  Registry& r = registry();
  std::shared_ptr<const PlannerFactory> old;  // released outside the lock
  {
    const std::lock_guard<std::mutex> lock(r.mutex);
    for (auto& e : r.entries) {
      if (e.first == name) {
        old = std::exchange(e.second, f);
        return;
      }
    }
    r.entries.emplace_back(name, std::move(f));
  }
}

bool unregister_planner(const std::string& name) {
  Registry& r = registry();
  std::shared_ptr<const PlannerFactory> old;  // released outside the lock
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (auto it = r.entries.begin(); it != r.entries.end(); ++it) {
    if (it->first == name) {
      old = std::move(it->second);
      r.entries.erase(it);
      return true;
    }
  }
  return false;
}

bool is_registered_planner(const std::string& name) { return find_factory(name) != nullptr; }

ScenarioSpec load_scenario_file_with_planners(const std::string& path, const Overrides& overrides) {
  Overrides ov = overrides;
  const std::optional<std::string> name = take_registered_algorithm(ov);
  ScenarioSpec spec = load_scenario_file(path, ov);
  if (name) spec.planner.algorithm = *name;
  return spec;
}

ScenarioSpec load_scenario_text_with_planners(std::string_view yaml, const std::string& file_name,
                                              const std::string& base_dir, const Overrides& overrides) {
  Overrides ov = overrides;
  const std::optional<std::string> name = take_registered_algorithm(ov);
  ScenarioSpec spec = load_scenario_text(yaml, file_name, base_dir, ov);
  if (name) spec.planner.algorithm = *name;
  return spec;
}

}  // namespace dmiasim

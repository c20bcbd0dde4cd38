// Makes a planner by the name the scenario and CLI use: dmia, dmia-repair (the hybrid), ais,
// astar, dstar-lite, and any planner registered at run time (a C++ plugin, a Python planner
// through the dmiasim module).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "planner/planner.h"
#include "scenario/loader.h"
#include "scenario/spec.h"

namespace dmiasim {

/// The planner names, in the order the CLI lists them: the built-in ones, then the registered
/// ones in registration order. A copy: the registry may change while the caller holds it.
std::vector<std::string> planner_names();

/// A planner configured from the scenario's planner section. Randomised planners draw from
/// their own stream Rng(seed, "planner.<name>"). Returns null for an unknown name.
/// A registered planner comes wrapped in a checking adapter (see register_planner).
std::unique_ptr<Planner> make_planner(const std::string& name, const PlannerSpec& spec, std::uint64_t seed);

/// Makes one instance of a registered planner for one run (a simulation owns it). Called with
/// the scenario's planner section and the run's seed, from whichever thread starts the run.
using PlannerFactory = std::function<std::unique_ptr<Planner>(const PlannerSpec& spec, std::uint64_t seed)>;

/// A registered planner that cannot answer at all (its code threw, e.g. a Python exception)
/// throws this from solve(); Simulation::run() ends the run with outcome `planner_error` and
/// keeps this text, so the outputs of the steps so far are still written.
class PlannerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Registers `name` for make_planner(), planner_names(), the compare engine and the CLI
/// (`--planner`, `--planners`). A name registered again is replaced. Throws std::invalid_argument
/// for a built-in name, or a name that is empty or holds anything but letters, digits, '-', '_'
/// and '.' (names travel in comma-separated lists and in folder names).
/// Every instance is wrapped so that it is scored like a built-in planner and cannot claim more
/// than it delivers: the cost is recomputed with evaluate() on the request's lattice, and a path
/// that is not a valid path from the start to the goal (check_path) gets status Infeasible (shown,
/// never driven), as a randomised built-in planner's best infeasible antibody does.
/// Thread-safe; planners made before a replacement keep working.
void register_planner(const std::string& name, PlannerFactory factory);

/// Removes a registered name; false when it was not registered. Built-in names are never removed.
bool unregister_planner(const std::string& name);

/// True for a name that register_planner() added (and not a built-in one).
bool is_registered_planner(const std::string& name);

/// load_scenario_file() / load_scenario_text() for callers that let `planner.algorithm` name a
/// registered planner. The scenario loader knows only the built-in names, so when the last
/// `planner.algorithm` override names a registered planner, every `planner.algorithm` override is
/// taken out before loading and the name is set on the loaded spec. A scenario file must still
/// name a built-in planner in its own `planner.algorithm`.
ScenarioSpec load_scenario_file_with_planners(const std::string& path, const Overrides& overrides);
ScenarioSpec load_scenario_text_with_planners(std::string_view yaml, const std::string& file_name,
                                              const std::string& base_dir, const Overrides& overrides);

}  // namespace dmiasim

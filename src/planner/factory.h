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
#include <utility>
#include <vector>

#include "core/params.h"
#include "planner/planner.h"
#include "scenario/loader.h"
#include "scenario/spec.h"

namespace dmiasim {

/// Makes one instance of a planner for one run (a simulation owns it). Called with the
/// scenario's planner section and the run's seed, from whichever thread starts the run.
using PlannerFactory = std::function<std::unique_ptr<Planner>(const PlannerSpec& spec, std::uint64_t seed)>;

/// What a planner states about itself, once: the registry's entry. The loop, the sweep grid,
/// the study tables, the CLI and the Python module read these instead of testing names.
struct PlannerInfo {
  std::string name{};  ///< as the scenario (`planner.algorithm`), the CLI and the tables spell it
  /// The scenario keys (as --set spells them) that can change this planner's runs: a key under
  /// `planner.` changes a run only when it is or lies under one of `reads` and under none of
  /// `ignores` (`planner.algorithm` changes every run). A registered planner reads
  /// `planner.<name>`, its own section, which reaches it raw in PlannerSpec::sections.
  std::vector<std::string> reads{};
  std::vector<std::string> ignores{};
  /// Whether the planner reads PlanRequest::danger.radius (R, planner.dmia.danger_radius); the
  /// loop leaves it 0 in the requests of a planner that does not.
  bool reads_danger_radius = true;
  /// The note every experiment table prints under a planner that is not the paper's algorithm
  /// under its own name (a hybrid); empty when none is needed.
  std::string note{};
  /// The caps the loop puts on each request from the scenario's planner section; null: none but
  /// the interrupt.
  std::function<Termination(const PlannerSpec&)> termination{};
  PlannerFactory make{};
  /// Its own scenario section `planner.<name>` (keys, types, ranges, defaults, help): the loader
  /// reads and checks it by this schema into PlannerSpec::params[name], the effective scenario
  /// writes it back, `dmiasim planners` and the docs tables print it. A registered planner may
  /// state one too (named after it; register_planner checks that the loader can apply it), and
  /// its section is then checked like a built-in one. None: no schema (a registered planner's
  /// section, if the scenario gives one, reaches it raw in PlannerSpec::sections).
  std::optional<SectionSchema> section{};
  /// The scenario's danger radius R (Definition 3) from its section: the loop's danger check uses
  /// it whatever the algorithm. Stated by the one entry whose section holds R.
  std::function<int(const PlannerSpec&)> danger_radius{};
  /// Under compare's --equal-time / --equal-evaluations, this planner's budget per event is what
  /// the planner named here used in the same seed's run (AIS-PP's is DMIA-PP's); empty: none.
  std::string budget_reference{};
  /// With a budget_reference: the fewest evaluations an event gets under --equal-evaluations (one
  /// generation's worth).
  std::function<long(const PlannerSpec&)> evaluation_floor{};
  /// Frames label the danger area's R under this planner's name (it searches in that area).
  bool draws_danger_area = false;
  /// It returns least-F paths (status exact): `dmiasim scen` checks its costs against the stored
  /// optima of a MovingAI or GPPC file.
  bool exact = false;
  /// It keeps its search across requests (D* Lite): `dmiasim scen` keeps one instance for a whole
  /// file and counts the queries whose goal was the previous one's.
  bool incremental = false;
  /// Where the name stands in the loader's list of allowed names (`planner.algorithm`'s
  /// messages list the exact planners first); registered planners follow, in registration order.
  int message_rank = 0;
};

/// The planner names, in the order the CLI lists them: the built-in ones, then the registered
/// ones in registration order. A copy: the registry may change while the caller holds it.
std::vector<std::string> planner_names();

/// A planner configured from the scenario's planner section. Randomised planners draw from
/// their own stream Rng(seed, "planner.<name>"). Returns null for an unknown name.
/// A registered planner comes wrapped in a checking adapter (see register_planner).
std::unique_ptr<Planner> make_planner(const std::string& name, const PlannerSpec& spec, std::uint64_t seed);

/// The entry of a built-in or registered planner (a copy); nullopt for an unknown name.
std::optional<PlannerInfo> planner_info(const std::string& name);

/// Whether the scenario key `key` (as --set spells it) can change a run of `algorithm` (see
/// PlannerInfo::reads). Keys outside `planner.` change every run; for an unknown name only
/// `planner.algorithm` does.
bool planner_reads_key(const std::string& algorithm, const std::string& key);

/// The caps the loop puts on the requests of `algorithm`'s runs (see PlannerInfo::termination).
Termination planner_termination(const std::string& algorithm, const PlannerSpec& spec);

/// The planner a scenario runs when it names none (the first built-in entry, DMIA-PP).
std::string default_planner_name();

/// The planners that state `exact` (least-F paths), in registry order: the built-in A* first.
std::vector<std::string> exact_planner_names();

/// What the scenario loader needs from the registry (scenario/loader.h): the allowed names, the
/// default, the built-in sections' schemas and the registered names.
PlannerCatalog planner_catalog();

/// `spec` with what a scenario file always has: the default algorithm if none is named, and every
/// built-in section at its defaults where it is missing (a spec built in code). The effective
/// scenario is written from this.
PlannerSpec complete_planner_spec(PlannerSpec spec);
ScenarioSpec complete_planner_spec(ScenarioSpec spec);

/// R of Definition 3 in cells, as the scenario's sections give it (PlannerInfo::danger_radius).
int scenario_danger_radius(const PlannerSpec& spec);

/// The budget pairs of compare's --equal-time / --equal-evaluations: {reference, follower}, in
/// registry order (PlannerInfo::budget_reference).
std::vector<std::pair<std::string, std::string>> budget_pairs();

/// The evaluation floor of `follower` under --equal-evaluations (PlannerInfo::evaluation_floor);
/// 1 when it states none.
long planner_evaluation_floor(const std::string& follower, const PlannerSpec& spec);

/// Whether frames label the danger area's R under `name` (PlannerInfo::draws_danger_area).
bool planner_draws_danger_area(const std::string& name);

/// The schema of `name`'s own section; nullopt for a planner without one or an unknown name.
std::optional<SectionSchema> planner_section(const std::string& name);

/// Whether the loop passes R in the requests of the planner named `name`; true for a name the
/// registry does not know (an unregistered planner object handed to a simulation directly).
bool planner_reads_danger_radius(const std::string& name);

/// The table note of `name` (PlannerInfo::note); empty when none is needed or the name is unknown.
std::string planner_note(const std::string& name);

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
/// Every instance is wrapped so that it keeps the contract of a built-in planner (a request with a
/// start outside the lattice, a goal outside or occupied, or start == goal gets the shared answer
/// of answer_trivial_request() without reaching it), is scored like one and cannot claim more
/// than it delivers: the cost is recomputed with evaluate() on the request's lattice, and a path
/// that is not a valid path from the start to the goal (check_path) gets status Infeasible (shown,
/// never driven), as a randomised built-in planner's best infeasible antibody does.
/// Thread-safe; planners made before a replacement keep working.
void register_planner(const std::string& name, PlannerFactory factory);

/// The same with the whole entry (a plugin that states which keys it reads, its caps, its note,
/// its section's schema). An empty `reads` becomes {"planner.<name>"}. Throws
/// std::invalid_argument, besides the cases above, for a schema the loader could not apply: not
/// named after the planner, a key name that is empty, dotted or repeated, a default outside its
/// key's type or range, or an `at_least` naming no earlier key.
void register_planner(PlannerInfo info);

/// Removes a registered name; false when it was not registered. Built-in names are never removed.
bool unregister_planner(const std::string& name);

/// True for a name that register_planner() added (and not a built-in one).
bool is_registered_planner(const std::string& name);

/// load_scenario_file() / load_scenario_text() for callers that let `planner.algorithm` (in the
/// file or in an override) name a registered planner, and let a registered planner have its own
/// section `planner.<name>` (checked by its schema into PlannerSpec::params when the entry states
/// one, else kept raw in PlannerSpec::sections, and handed to its factory).
/// The plain forms load_scenario_file(path, overrides) and load_scenario_text(yaml, file, dir,
/// overrides) below are the same.
ScenarioSpec load_scenario_file_with_planners(const std::string& path, const Overrides& overrides = {});
ScenarioSpec load_scenario_text_with_planners(std::string_view yaml, const std::string& file_name,
                                              const std::string& base_dir, const Overrides& overrides = {});

/// load_scenario_file() and load_scenario_text() with what the registry knows (planner_catalog()).
ScenarioSpec load_scenario_file(const std::string& path, const Overrides& overrides = {});
ScenarioSpec load_scenario_text(std::string_view yaml, const std::string& file_name, const std::string& base_dir,
                                const Overrides& overrides = {});

}  // namespace dmiasim

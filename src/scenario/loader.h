// YAML scenario file -> ScenarioSpec. The only code that includes yaml-cpp.
// Every problem is an InputError naming file:line:col, the key path and the fix.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "scenario/spec.h"

namespace dmiasim {

/// `key.path=value` overrides (CLI --set, --seed, --planner, --max-steps), applied to the YAML
/// tree before validation, so an override is checked exactly like the file's own keys.
/// The value is parsed as a YAML scalar or flow sequence.
using Overrides = std::vector<std::pair<std::string, std::string>>;

/// What the planner registry tells the loader (planner/factory.h, planner_catalog()): the loader
/// itself knows no planner.
struct PlannerCatalog {
  /// The names `planner.algorithm` may take, in the order messages list them.
  std::vector<std::string> names;
  /// The algorithm of a scenario that names none.
  std::string default_name;
  /// The planners' own sections `planner.<name>`, read and checked by these schemas, in the order
  /// messages list them after `algorithm`; each is in PlannerSpec::params, given or defaulted.
  std::vector<SectionSchema> sections;
  /// Registered planners: `planner.algorithm` may name them too, and a section `planner.<name>`
  /// of one is kept raw (PlannerSpec::sections) unless `sections` holds its schema.
  std::vector<std::string> raw;
};

/// Loads and validates a scenario file. Relative paths in it resolve against its folder.
/// `planners` is what the planner registry knows (callers above it use
/// load_scenario_file_with_planners() in planner/factory.h).
ScenarioSpec load_scenario_file(const std::string& path, const Overrides& overrides, const PlannerCatalog& planners);

/// The same from text; `file_name` is used in messages, `base_dir` resolves relative paths.
ScenarioSpec load_scenario_text(std::string_view yaml, const std::string& file_name, const std::string& base_dir,
                                const Overrides& overrides, const PlannerCatalog& planners);

/// The effective scenario: every key with defaults filled in, in the file's own key names,
/// such that writing it back as YAML and loading it gives the same spec.
nlohmann::json spec_to_json(const ScenarioSpec& spec);

}  // namespace dmiasim

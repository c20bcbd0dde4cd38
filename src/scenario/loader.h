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

/// Loads and validates a scenario file. Relative paths in it resolve against its folder.
/// `registered_planners`: names, besides the built-in planners, that `planner.algorithm` may
/// name, each allowed a section `planner.<name>` of its own that is kept raw
/// (PlannerSpec::sections); the planner registry passes its names (planner/factory.h).
ScenarioSpec load_scenario_file(const std::string& path, const Overrides& overrides = {},
                                const std::vector<std::string>& registered_planners = {});

/// The same from text; `file_name` is used in messages, `base_dir` resolves relative paths.
ScenarioSpec load_scenario_text(std::string_view yaml, const std::string& file_name, const std::string& base_dir,
                                const Overrides& overrides = {},
                                const std::vector<std::string>& registered_planners = {});

/// The effective scenario: every key with defaults filled in, in the file's own key names,
/// such that writing it back as YAML and loading it gives the same spec.
nlohmann::json spec_to_json(const ScenarioSpec& spec);

}  // namespace dmiasim

// The clonal planners' parameters in a PlannerSpec, typed: a test's view of what the loader read
// into `planner.dmia` and `planner.ais` (PlannerSpec::params, checked by the registry's schemas).
#pragma once

#include <string>

#include "planner/clonal/params.h"
#include "scenario/spec.h"

namespace dmiasim {

inline const ParamSection* param_section(const PlannerSpec& p, const std::string& name) {
  const auto it = p.params.find(name);
  return it == p.params.end() ? nullptr : &it->second;
}
inline DmiaParams dmia_of(const PlannerSpec& p) { return dmia_params(param_section(p, "dmia")); }
inline AisParams ais_of(const PlannerSpec& p) { return ais_params(param_section(p, "ais")); }

}  // namespace dmiasim

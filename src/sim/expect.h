// The `expect:` block of a scenario checked against a run's result (dmiasim run --check).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "scenario/spec.h"

namespace dmiasim {

/// The numbers of a finished run that expectations can name.
struct RunResult {
  std::string outcome;  ///< reached | timeout | no_path
  long collisions = 0;
  long replans = 0;
  double f = 0.0;  ///< executed F
  long steps = 0;
  long fallbacks = 0;        ///< events answered by an exact fallback search
  long infeasible = 0;       ///< events with status infeasible
  long danger_replans = 0;   ///< danger-triggered replans
};

/// The numbers above from a summary.json (what `run --check` and `sweep --check` both read).
RunResult run_result_from_summary(const nlohmann::json& summary);

struct ExpectReport {
  int checked = 0;  ///< expectations present in the spec
  /// One line per failed expectation: "expect.replans_max: expected <= 3, got 5".
  std::vector<std::string> failures;
  bool ok() const { return failures.empty(); }
};

ExpectReport check_expectations(const ExpectSpec& expect, const RunResult& result);

}  // namespace dmiasim

// The `expect:` block of a scenario checked against a run's result (dmiasim run --check).
#pragma once

#include <string>
#include <vector>

#include "scenario/spec.h"

namespace dmiasim {

/// The numbers of a finished run that expectations can name.
struct RunResult {
  std::string outcome;  ///< reached | timeout | no_path
  long collisions = 0;
  long replans = 0;
  double f = 0.0;  ///< executed F
  long steps = 0;
};

struct ExpectReport {
  int checked = 0;  ///< expectations present in the spec
  /// One line per failed expectation: "expect.replans_max: expected <= 3, got 5".
  std::vector<std::string> failures;
  bool ok() const { return failures.empty(); }
};

ExpectReport check_expectations(const ExpectSpec& expect, const RunResult& result);

}  // namespace dmiasim

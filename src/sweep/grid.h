// The runs of a sweep: `--set KEY=V1,V2,...` axes crossed with each other and with the seeds,
// in one canonical order, each with a run id that depends only on its parameters and seed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace dmiasim {

/// One `--set` option: a key path and the values it takes, as typed.
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};

/// Splits a value list on commas outside brackets, braces and quotes, so `[5,6]` and
/// `{box: [1, 2]}` stay one value. Throws InputError (key `--set`) on an empty entry or
/// unbalanced brackets. `key` is used in messages.
std::vector<std::string> split_values(const std::string& key, const std::string& list);

/// Parses `KEY=V1,V2,...`. Throws InputError (key `--set`).
SweepAxis parse_axis(const std::string& text);

/// Checks a set of axes: no key twice, no `seed` (that is --seeds). Throws InputError.
void check_axes(const std::vector<SweepAxis>& axes);

/// One parameter combination: (key, value) in axis order.
using Params = std::vector<std::pair<std::string, std::string>>;

/// Every combination, the first axis varying slowest. No axes: one empty combination.
std::vector<Params> combinations(const std::vector<SweepAxis>& axes);

/// {key: value, ...} with the values as the strings typed (keys sorted by the JSON object).
nlohmann::json params_json(const Params& params);

/// The first 16 hex digits of SHA-256 over {"params": ..., "seed": ...} in compact JSON: the
/// same for the same parameters and seed whatever the axis order, --jobs or --shard.
std::string run_id(const Params& params, std::uint64_t seed);

struct SweepRun {
  std::size_t index = 0;  ///< position in the canonical order (combination-major, seeds fastest)
  std::size_t combination = 0;
  Params params;
  std::uint64_t seed = 0;
  std::string id;
  /// SweepGrid only: the run equals another one, because a key that does not apply to the run's
  /// planner (planner.dmia.clones for ais, ...) is at another value than its axis's first.
  bool duplicate = false;
};

/// Whether `key` can change a run of `algorithm`: a key under `planner.` only when the planner's
/// registry entry reads it (planner/factory.h, PlannerInfo::reads); every other key for every
/// planner.
bool key_applies(const std::string& key, const std::string& algorithm);

/// The largest sweep (combinations x seeds) run_sweep accepts.
inline constexpr std::size_t kMaxSweepRuns = 100'000'000;

/// The runs of a sweep made one at a time, so a sweep of a million combinations is never held in
/// memory. Keys that do not apply to a run's planner are dropped from its params (and its id):
/// the combinations that differ only in them are the same run, and all but the one at the axes'
/// first values are marked duplicate.
class SweepGrid {
 public:
  /// `base_algorithm`: the scenario's planner.algorithm, used when no axis sets it. Throws
  /// InputError (key `--set`) when there are more than kMaxSweepRuns runs.
  SweepGrid(std::vector<SweepAxis> axes, std::vector<std::uint64_t> seeds, std::string base_algorithm);
  std::size_t size() const { return combinations_ * seeds_.size(); }
  std::size_t combinations() const { return combinations_; }
  /// Combination `c` (the first axis varying slowest), all keys.
  Params combination(std::size_t c) const;
  /// Run `index` in canonical order (as expand(), with the planner rule above).
  SweepRun run(std::size_t index) const;

 private:
  std::vector<SweepAxis> axes_;
  std::vector<std::uint64_t> seeds_;
  std::string base_algorithm_;
  std::size_t combinations_ = 1;
};

/// The cross product of the combinations and the seeds, in canonical order.
std::vector<SweepRun> expand(const std::vector<SweepAxis>& axes, const std::vector<std::uint64_t>& seeds);

/// `--shard K/N`: this process runs the runs with index % n == k - 1.
struct Shard {
  std::size_t k = 1;  ///< 1-based
  std::size_t n = 1;
  bool contains(std::size_t index) const { return index % n == k - 1; }
};

/// Parses "K/N" with 1 <= K <= N. Throws InputError (key `--shard`).
Shard parse_shard(const std::string& text);

}  // namespace dmiasim

// `dmiasim sweep`: the cross product of `--set` value lists and seeds, each run exactly as
// `dmiasim run` does it, on worker threads (a run is single-threaded and shares nothing), one
// JSON line per run appended to DIR/results.jsonl. Resumable: run ids already there are skipped.
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/model.h"
#include "scenario/spec.h"
#include "sim/outputs.h"
#include "sweep/grid.h"

namespace dmiasim {

enum class ProgressStyle { None, Bar, Lines };

struct SweepOptions {
  std::string scenario;
  std::vector<std::string> sets;  ///< "KEY.PATH=V1,V2,..." (each one axis)
  std::string seeds;              ///< "1-20", "1,3,5"; empty: the scenario's own seed
  unsigned jobs = 1;              ///< worker threads (>= 1)
  std::string out_dir;
  std::string shard;              ///< "K/N"; empty: 1/1
  std::string frames;             ///< none | events | every; empty: none (the scenario's setting is ignored)
  bool keep_runs = false;         ///< write DIR/runs/<run-id>/ even without frames
  bool check = false;             ///< check each run's expect: block; exit 1 if one fails
  bool fsync = false;             ///< fsync results.jsonl after every line
  ProgressStyle progress = ProgressStyle::None;
  double progress_every_s = 5.0;  ///< Lines: seconds between lines
  std::string version;            ///< for summary.json
  /// Makes the frame writer of a run (the app's renderer); empty: this build cannot draw frames.
  /// Called from worker threads; the writer it returns is used by that thread only.
  std::function<FrameWriter(const Model&)> make_frame_writer;
};

/// The line a run writes: {"inputs_sha256", "params", "run_id", "seed", "summary"} (keys sorted,
/// compact); inputs_sha256 names the scenario text and input files the sweep was made from.
std::string result_line(const SweepRun& run, const nlohmann::json& summary, const std::string& inputs_sha256);

/// The expectations of `expect` checked against a stored summary (what `run --check` checks).
std::vector<std::string> check_summary(const ExpectSpec& expect, const nlohmann::json& summary);

/// Runs the sweep; returns the exit code: kExitOk, kExitCheckFailed (a run failed --check),
/// kExitBadInput (nothing ran) or kExitInternal (I/O error or a run that threw).
/// Results go to stdout (`out`: a closing summary line), messages and progress to `err`.
int run_sweep(const SweepOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dmiasim

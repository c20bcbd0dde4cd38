// What `dmiasim run` writes: summary.json, events.jsonl, trajectory.csv, and optionally lattice
// PGM dumps and PNG frames. Everything goes into DIR.tmp-<pid> and is renamed to DIR at the end,
// so a reader never sees half a run. Also the folder rules shared by run, compare and sweep.
#pragma once

#include <cstdio>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "model/model.h"
#include "sim/simulation.h"
#include "sim/snapshot.h"

namespace dmiasim {

/// An output file or folder could not be written (the CLI exits 3).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Draws a snapshot into a PNG file at the given path (the renderer, owned by the caller).
using FrameWriter = std::function<void(const Snapshot&, const std::string& path)>;

struct OutputOptions {
  std::string dir;            ///< the final output folder
  bool force = false;         ///< replace an existing dir
  FramesMode frames = FramesMode::None;
  bool dump_lattice = false;
  std::string version;        ///< program version for summary.json
  FrameWriter frame_writer;   ///< required when frames != None
  /// Optional: waits until every frame given to frame_writer is on disk (a writer that encodes on
  /// another thread) and throws its failure. Called before summary.json is written, and before
  /// the temporary folder is removed after a failure (then its exception is dropped).
  std::function<void()> frame_sync;
};

/// The frames mode a command's --frames value names ("none", "events", "every", as in
/// output.frames); nullopt for any other text. The one parser behind every --frames.
std::optional<FramesMode> frames_mode_named(std::string_view name);
/// The name of a frames mode, as output.frames and --frames spell it.
std::string_view frames_mode_name(FramesMode mode);

/// What a command puts on top of the scenario's output: section; unset keeps the scenario's value.
struct OutputChoices {
  std::optional<FramesMode> frames;  ///< run --frames; sweep always sets it (default none)
  std::optional<bool> dump_lattice;  ///< run --dump-lattice sets true; sweep sets false
};

/// The one place a run's OutputOptions are filled (run, sweep, Python): the folder, force and
/// version, the scenario's `output` section, and the command's choices on top. The frame writer
/// and frame_sync stay the caller's (they are the renderer).
OutputOptions output_options(const OutputSpec& output, const OutputChoices& choices, std::string dir, bool force,
                             std::string version);

/// "out/<slug of the scenario name>" (see name_slug).
std::string default_output_dir(const ScenarioSpec& spec);

/// A scenario name as one safe folder name: ASCII letters, digits, '-', '_' and '.' kept, every
/// other byte (including '/', NUL, controls, non-ASCII) '_', a leading '.' '_', at most 100
/// bytes; empty gives "scenario". Names that are already safe come out unchanged.
std::string name_slug(std::string_view name);

/// A name for the terminal: control characters (C0, DEL, C1) and Unicode bidi controls (U+200E,
/// U+200F, U+202A-U+202E, U+2066-U+2069) written as \xNN / \u{NNNN}, so no name can move the
/// cursor, recolour or reorder what is printed after it.
std::string display_name(std::string_view name);

/// Checks an output folder named by the user, before any work: refuses "", ".", "..", "/" and a
/// path that exists but is not a folder (a file is never replaced, even with force); with force an
/// existing folder is replaced only if it is empty or holds `marker` (the file every output of that
/// command has, e.g. summary.json), so a mistyped --out cannot delete a source tree. Returns the
/// path without trailing slashes. Throws OutputError with the reason.
std::string checked_output_dir(const std::string& dir, bool force, const std::string& marker);

/// A new, empty temporary folder beside `dir` (DIR.tmp-<pid>, shortened to fit a 255-byte file
/// name, with -2, -3... if one exists: nothing is ever removed to make room). Throws OutputError.
std::string make_temp_dir(const std::string& dir);

/// Moves the finished folder `tmp` to `dir`; an existing folder at `dir` is replaced only with
/// force (and checked_output_dir's rules), and is kept if the move fails. Throws OutputError.
void publish_dir(const std::string& tmp, const std::string& dir, bool force, const std::string& marker);

/// Numbers of the planner's wall time over all events, ms.
struct WallStats {
  double total_ms = 0.0, median_ms = 0.0, p95_ms = 0.0, max_ms = 0.0;
};
WallStats wall_stats(std::vector<double> wall_ms);

/// One events.jsonl line (without the newline). `lattice_file` empty -> null.
nlohmann::json event_json(const PlanEvent& ev, const std::string& lattice_file);

/// The summary.json object (keys sorted; only the planner_wall_ms fields vary between runs).
/// `written`: the options the run's outputs were written with (frames none for a run that wrote
/// none); the effective scenario's output.frames and output.dump_lattice then say what was written.
/// Null keeps the scenario's own values (a summary asked for between runs).
nlohmann::json summary_json(const Simulation& sim, const std::string& version, const OutputOptions* written = nullptr);

/// "event_0003_step_00016" / "step_00016".
std::string event_stem(const PlanEvent& ev);
std::string step_stem(long step);

/// Writes a run as it happens. Construct (creates the temporary folder), attach as the
/// simulation's observer, run, then finish() to write the summary and move the folder in place.
class RunWriter final : public SimObserver {
 public:
  /// Throws OutputError when the temporary folder cannot be made.
  explicit RunWriter(OutputOptions options);
  ~RunWriter() override;  ///< removes the temporary folder unless finish() succeeded
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  void on_event(const Simulation& sim, const PlanEvent& event) override;
  void on_step(const Simulation& sim) override;

  /// Writes summary.json and renames the temporary folder to options.dir (replacing it only
  /// with force). Returns the summary. Throws OutputError.
  nlohmann::json finish(const Simulation& sim);

  const std::string& temp_dir() const { return tmp_dir_; }

 private:
  void write_frame(const Snapshot& snap, const std::string& name);
  void close_files();

  OutputOptions opt_;
  std::string tmp_dir_;
  std::FILE* events_ = nullptr;
  std::FILE* trajectory_ = nullptr;
  bool finished_ = false;
};

/// A whole run with its outputs: attaches a RunWriter for `options` as the simulation's observer,
/// runs to the end, finishes the writer (summary.json, the folder moved in place) and detaches it.
/// Returns the summary. Throws OutputError.
nlohmann::json run_and_write(Simulation& sim, const OutputOptions& options);

}  // namespace dmiasim

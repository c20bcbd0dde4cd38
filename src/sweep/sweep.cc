#include "sweep/sweep.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <system_error>
#include <thread>

#include "core/error.h"
#include "core/interrupt.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "sim/expect.h"
#include "sim/sha256.h"
#include "sim/simulation.h"
#include "study/compare_report.h"
#include "sweep/results.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

/// A run's overrides: the swept values, its seed and the sweep's frames mode (the file's
/// output.frames and output.dump_lattice are not used: frames only with --frames), as ordinary
/// overrides so each run's effective scenario says what it wrote.
Overrides overrides_of(const Params& params, std::uint64_t seed, const std::string& frames) {
  Overrides o(params.begin(), params.end());
  o.emplace_back("seed", std::to_string(seed));
  o.emplace_back("output.frames", frames);
  o.emplace_back("output.dump_lattice", "false");
  return o;
}

std::string describe(const Params& params) {
  std::string s;
  for (const auto& [k, v] : params) s += (s.empty() ? "" : ", ") + k + "=" + v;
  return s.empty() ? "(no --set)" : s;
}

std::string duration_text(double s) {
  const long total = static_cast<long>(s + 0.5);
  char buf[32];
  if (total >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", total / 3600, (total / 60) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", total / 60, total % 60);
  }
  return buf;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

/// What a sweep folder's results were made from: the scenario's text and every input file it
/// and the --set values name (maps of each kind, the image a ROS map YAML names).
struct SweepIdentity {
  std::string scenario;      ///< the path as given
  std::string scenario_sha;  ///< SHA-256 of its text
  json inputs;               ///< sweep.json's "inputs": {"scenario": sha, absolute path: sha}
  std::string inputs_sha;    ///< SHA-256 of `inputs` (sweep.json)
  /// What every results line carries as inputs_sha256: the same contents keyed by path relative
  /// to the scenario's folder, so a copied or moved folder tree keeps its identity.
  std::string line_sha;
};

SweepIdentity identity_of(const std::string& scenario, const std::set<std::string>& input_files) {
  SweepIdentity id;
  id.scenario = scenario;
  id.scenario_sha = sha256_hex(file_text(scenario));
  id.inputs = json::object();
  id.inputs["scenario"] = id.scenario_sha;  // by role, not by path: a resume from another folder is the same sweep
  json relative = json::object();
  relative["scenario"] = id.scenario_sha;
  std::error_code ec;
  const fs::path base = fs::absolute(fs::path(scenario), ec).parent_path();
  for (const std::string& f : input_files) {
    const std::string sha = sha256_hex(file_text(f));
    id.inputs[f] = sha;
    relative["file:" + fs::path(f).lexically_relative(base).generic_string()] = sha;
  }
  id.inputs_sha = sha256_hex(id.inputs.dump());
  id.line_sha = sha256_hex(relative.dump());
  return id;
}

/// Whether DIR holds this sweep's results: every results line names the inputs it was made from
/// (inputs_sha256), so a folder is recognised even when its sweep.json is missing, empty or
/// truncated; sweep.json names the scenario and each input's SHA-256, for a message that says
/// what changed. Lines from before inputs_sha256 existed are judged by sweep.json alone. A
/// missing or unreadable sweep.json is written again (atomically) once the lines agree.
int check_folder(const std::string& dir, const SweepIdentity& id, const ResultsScan& scan, const std::string& results_path,
                 std::ostream& err) {
  const std::string path = (fs::path(dir) / "sweep.json").string();
  enum class Manifest { Absent, Unreadable, Valid } state = Manifest::Absent;
  json m;
  std::error_code ec;
  if (fs::exists(fs::symlink_status(path, ec))) {
    const std::string text = file_text(path);
    m = json_too_deep(text, kMaxJsonDepth) ? json() : json::parse(text, nullptr, false);
    state = m.is_object() && m.contains("scenario_sha256") && m["scenario_sha256"].is_string() ? Manifest::Valid : Manifest::Unreadable;
  }
  auto manifest_problem = [&]() -> std::string {
    if (state != Manifest::Valid) return "";
    if (m.value("scenario_sha256", "") != id.scenario_sha) {
      const std::string name = m.contains("scenario") && m["scenario"].is_string() ? m["scenario"].get<std::string>() : "?";
      return "holds results of another scenario (" + name + ", different contents)";
    }
    if (m.contains("inputs_sha256") && m.value("inputs_sha256", "") != id.inputs_sha) {
      std::string changed;
      const json old = m.value("inputs", json::object());
      for (auto it = id.inputs.begin(); it != id.inputs.end(); ++it) {
        if (!old.is_object() || old.value(it.key(), "") != it.value()) changed += (changed.empty() ? "" : ", ") + it.key();
      }
      return "holds results made from other input files (changed since: " + (changed.empty() ? "the set of files" : changed) + ")";
    }
    return "";
  };
  std::size_t legacy = 0, foreign_line = 0;
  for (std::size_t i = 0; i < scan.records.size(); ++i) {
    const json& r = scan.records[i];
    if (!r.contains("inputs_sha256")) {
      ++legacy;
    } else if (!r["inputs_sha256"].is_string() || r["inputs_sha256"].get<std::string>() != id.line_sha) {
      foreign_line = scan.record_lines[i];
      break;
    }
  }
  if (foreign_line > 0) {
    std::string problem = manifest_problem();
    if (problem.empty()) problem = "holds results of another scenario, or made from input files that have changed since";
    err << "dmiasim sweep: " << dir << " " << problem << " (" << results_path << ":" << foreign_line
        << ": its inputs_sha256 is not this sweep's); give this sweep its own --out\n";
    return kExitBadInput;
  }
  if (state == Manifest::Valid) {
    if (const std::string problem = manifest_problem(); !problem.empty()) {
      err << "dmiasim sweep: " << dir << " " << problem << "; give this sweep its own --out\n";
      return kExitBadInput;
    }
    return kExitOk;
  }
  if (legacy > 0) {
    err << "dmiasim sweep: " << dir << ": sweep.json is " << (state == Manifest::Absent ? "missing" : "unreadable (empty or truncated)")
        << " and " << legacy << (legacy == 1 ? " results line does" : " results lines do")
        << " not say which inputs made them (written by an older dmiasim): cannot tell whether they are this sweep's; "
           "give this sweep its own --out, or put the folder's sweep.json back\n";
    return kExitBadInput;
  }
  if (state == Manifest::Unreadable) {
    err << "dmiasim sweep: " << path << " was unreadable (empty or truncated); written again"
        << (scan.records.empty() ? "" : " (the results lines are this sweep's)") << "\n";
  }
  const json manifest = {{"scenario", id.scenario}, {"scenario_sha256", id.scenario_sha}, {"inputs", id.inputs},
                         {"inputs_sha256", id.inputs_sha}, {"line_inputs_sha256", id.line_sha}};
  try {
    write_file_atomically(path, manifest.dump(2) + "\n");
  } catch (const SweepIoError& e) {
    err << "dmiasim sweep: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitOk;
}

/// Temporary run folders (runs/<id>.tmp-<pid>, and .old-<pid> ones moved aside for a rerun) of
/// processes that are gone: a sweep killed mid-run leaves them; this one holds the folder's lock,
/// so no other sweep is writing there. Returns the names removed.
std::vector<std::string> remove_stale_run_folders(const std::string& dir) {
  static const std::regex kTemp(R"(.+\.(tmp|old)-([0-9]{1,10})(-[0-9]+)?)");
  std::vector<std::string> removed;
  std::error_code ec;
  const fs::path runs = fs::path(dir) / "runs";
  if (!fs::is_directory(fs::symlink_status(runs, ec))) return removed;
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(runs, ec)) {
    const std::string name = e.path().filename().string();
    std::smatch mt;
    if (!std::regex_match(name, mt, kTemp)) continue;
    const long pid = std::stol(mt[2].str());
    if (pid == static_cast<long>(::getpid())) continue;
    // Alive: signal 0 is delivered, or refused for lack of permission (the process exists).
    const bool alive = pid > 0 && pid <= std::numeric_limits<pid_t>::max() &&
                       (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
    if (alive) continue;
    stale.push_back(e.path());
  }
  std::sort(stale.begin(), stale.end());
  for (const fs::path& p : stale) {
    fs::remove_all(p, ec);
    if (!ec) removed.push_back("runs/" + p.filename().string());
  }
  return removed;
}

}  // namespace

std::string result_line(const SweepRun& run, const json& summary, const std::string& inputs_sha256) {
  const json line = {{"inputs_sha256", inputs_sha256}, {"run_id", run.id}, {"params", params_json(run.params)},
                     {"seed", run.seed}, {"summary", summary}};
  return line.dump();
}

std::vector<std::string> check_summary(const ExpectSpec& expect, const json& summary) {
  return check_expectations(expect, run_result_from_summary(summary)).failures;
}

int run_sweep(const SweepOptions& o, std::ostream& out, std::ostream& err) {
  // ---- Everything that can be bad input is checked before anything runs or is written. ----
  std::vector<SweepAxis> axes;
  std::vector<std::uint64_t> seeds;
  Shard shard;
  const std::string frames_name = o.frames.empty() ? "none" : o.frames;
  const std::optional<FramesMode> frames = frames_mode_named(frames_name);
  try {
    for (const std::string& s : o.sets) axes.push_back(parse_axis(s));
    check_axes(axes);
    if (!o.seeds.empty()) seeds = parse_seeds(o.seeds);
    if (!o.shard.empty()) shard = parse_shard(o.shard);
  } catch (const InputError& e) {
    err << "dmiasim sweep: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!frames) {
    err << "dmiasim sweep: --frames " << o.frames << ": expected none, events or every\n";
    return kExitBadInput;
  }
  if (*frames != FramesMode::None && !o.make_frame_writer) {
    err << "dmiasim sweep: --frames " << o.frames << " needs the renderer, which this build lacks; use --frames none\n";
    return kExitBadInput;
  }
  if (o.jobs < 1) {
    err << "dmiasim sweep: --jobs must be at least 1\n";
    return kExitBadInput;
  }
  if (o.out_dir.empty()) {
    err << "dmiasim sweep: --out DIR is required\n";
    return kExitBadInput;
  }
  // Validation is per axis value, not per combination: each value is loaded once with every
  // other axis at its first value (sum, not product, of the list lengths), so a million
  // combinations start at once; a combination whose values are bad only together is reported
  // when it runs (an error line, exit 2). SIGINT/SIGTERM stop this loop too.
  std::vector<Params> probes;
  {
    Params first;
    for (const SweepAxis& a : axes) first.emplace_back(a.key, a.values.front());
    probes.push_back(first);
    for (std::size_t k = 0; k < axes.size(); ++k) {
      for (std::size_t v = 1; v < axes[k].values.size(); ++v) {
        Params p = first;
        p[k].second = axes[k].values[v];
        probes.push_back(std::move(p));
      }
    }
  }
  std::size_t planned = std::max<std::size_t>(seeds.size(), 1);  // runs, for a message before the grid exists
  for (const SweepAxis& a : axes) planned = a.values.size() > kMaxSweepRuns / planned ? kMaxSweepRuns : planned * a.values.size();
  // A signal before any run started: nothing is written; said as the end of a sweep says it.
  auto stopped_early = [&](std::size_t left) {
    err << "dmiasim sweep: interrupted by " << (interrupt_signal() == SIGTERM ? "SIGTERM" : "SIGINT") << "; 0 runs written, "
        << left << " left (0 stopped mid-run, not written); run the same command again to resume\n";
    return interrupt_exit_code();
  };
  std::string base_algorithm;
  std::set<std::string> input_files;  // every file a probed scenario reads (resume hashes them)
  for (const Params& p : probes) {
    if (interrupt_requested()) return stopped_early(planned);
    try {
      // The first seed stands for all: a seed is a plain integer and cannot make a spec invalid.
      const Model model = compile(load_scenario_file_with_planners(
          o.scenario, overrides_of(p, seeds.empty() ? 0 : seeds.front(), frames_name)));
      if (seeds.empty()) seeds.push_back(model.spec.seed);
      if (base_algorithm.empty()) base_algorithm = model.spec.planner.algorithm;
      if (!model.spec.map.file_resolved.empty()) input_files.insert(model.spec.map.file_resolved);
      if (!model.spec.map.image_resolved.empty()) input_files.insert(model.spec.map.image_resolved);
      if (!make_scenario_planner(model)) {
        err << "dmiasim sweep: " << o.scenario << ": planner.algorithm: planner '" << model.spec.planner.algorithm
            << "' is not built into this dmiasim (combination " << describe(p) << ")\n";
        return kExitBadInput;
      }
    } catch (const InputError& e) {
      err << "dmiasim sweep: " << e.what() << (probes.size() > 1 ? " (combination " + describe(p) + ")" : "") << "\n";
      return kExitBadInput;
    }
  }
  std::optional<SweepGrid> grid_holder;
  try {
    grid_holder.emplace(axes, seeds, base_algorithm);
  } catch (const InputError& e) {
    err << "dmiasim sweep: " << e.what() << "\n";
    return kExitBadInput;
  }
  const SweepGrid& grid = *grid_holder;
  // ---- The folder, the manifest, what is already done, the lock. ----
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) {
    err << "dmiasim sweep: cannot create " << o.out_dir << ": " << ec.message() << "\n";
    return kExitInternal;
  }
  const SweepIdentity identity = identity_of(o.scenario, input_files);
  const std::string results_path = (fs::path(o.out_dir) / "results.jsonl").string();
  const bool had_results = fs::exists(fs::symlink_status(results_path, ec));
  std::unique_ptr<ResultsAppender> appender;
  try {
    appender = std::make_unique<ResultsAppender>(results_path, o.fsync);
  } catch (const SweepIoError& e) {
    err << "dmiasim sweep: " << e.what() << "\n";
    return kExitInternal;
  }
  // Under the lock: the folder is this sweep's (from its lines, then sweep.json) before anything
  // in it changes; a refused folder is left as it was.
  if (const int rc = check_folder(o.out_dir, identity, appender->existing(), results_path, err); rc != kExitOk) {
    appender.reset();
    if (!had_results) fs::remove(results_path, ec);
    return rc;
  }
  try {
    appender->drop_torn_tail();
  } catch (const SweepIoError& e) {
    err << "dmiasim sweep: " << e.what() << "\n";
    return kExitInternal;
  }
  if (const std::vector<std::string> removed = remove_stale_run_folders(o.out_dir); !removed.empty()) {
    std::string names;
    for (std::size_t i = 0; i < removed.size() && i < 5; ++i) names += (i == 0 ? "" : ", ") + removed[i];
    if (removed.size() > 5) names += " and " + std::to_string(removed.size() - 5) + " more";
    err << "dmiasim sweep: removed " << removed.size() << (removed.size() == 1 ? " temporary run folder" : " temporary run folders")
        << " of a stopped sweep in " << o.out_dir << ": " << names << " (their runs are not in results.jsonl and run again)\n";
  }
  const ResultsScan& done_scan = appender->existing();
  if (done_scan.truncated_tail) {
    err << "dmiasim sweep: " << results_path << ": dropped an incomplete last line (an interrupted run); it runs again\n";
  }
  for (std::size_t line : done_scan.bad_lines) {
    err << "dmiasim sweep: " << results_path << ":" << line << ": not a result line; ignored\n";
  }

  std::atomic<std::size_t> check_failures{0}, bad_combinations{0};
  std::mutex err_mutex;  // workers' messages and the progress share stderr
  const bool bar = o.progress == ProgressStyle::Bar;
  auto message = [&](const std::string& text) {
    std::lock_guard<std::mutex> lock(err_mutex);
    err << (bar ? "\r\033[K" : "") << text << "\n";
    err.flush();
  };
  auto check_run = [&](const SweepRun& r, const json& summary, const ExpectSpec& expect) {
    if (!o.check) return;
    const std::vector<std::string> failures = check_summary(expect, summary);
    if (failures.empty()) return;
    ++check_failures;
    for (const std::string& f : failures) message("check: run " + r.id + " (" + describe(r.params) + ", seed " + std::to_string(r.seed) + "): " + f);
  };

  std::map<std::string, const json*> done_by_id;
  for (const json& rec : done_scan.records) done_by_id.emplace(rec["run_id"].get<std::string>(), &rec);
  // The runs to do, as indexes into the grid (8 bytes a run; the runs themselves are made when
  // they start). Duplicates (keys that do not apply to the run's planner) are not run at all.
  std::vector<std::size_t> todo;
  std::size_t skipped = 0, duplicates = 0, sweep_total = 0, shard_total = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if ((i & 1023) == 0 && i > 0 && interrupt_requested()) return stopped_early(grid.size() - skipped - duplicates);
    const SweepRun r = grid.run(i);
    if (r.duplicate) {
      ++duplicates;
      continue;
    }
    ++sweep_total;
    if (!shard.contains(r.index)) continue;
    ++shard_total;
    const auto it = done_by_id.find(r.id);
    if (it == done_by_id.end()) {
      todo.push_back(i);
      continue;
    }
    ++skipped;
    // A resumed run is checked from its stored summary.
    if (o.check && it->second->contains("summary")) {
      try {
        const ScenarioSpec spec =
            load_scenario_file_with_planners(o.scenario, overrides_of(r.params, r.seed, frames_name));
        check_run(r, (*it->second)["summary"], spec.expect);
      } catch (const InputError& e) {
        message("dmiasim sweep: " + std::string(e.what()) + " (combination " + describe(r.params) + ")");
        ++bad_combinations;
      }
    }
  }
  const unsigned jobs = static_cast<unsigned>(std::min<std::size_t>(o.jobs, std::max<std::size_t>(todo.size(), 1)));
  if (o.progress != ProgressStyle::None) {
    message("sweep: " + std::to_string(sweep_total) + (sweep_total == 1 ? " run" : " runs") +
            (duplicates > 0 ? " (" + std::to_string(duplicates) + (duplicates == 1 ? " duplicate" : " duplicates") +
                                  " not run: their planner ignores a swept key)"
                            : "") +
            (shard.n > 1 ? ", shard " + std::to_string(shard.k) + "/" + std::to_string(shard.n) + " has " + std::to_string(shard_total) : "") +
            ", " + std::to_string(skipped) + " already in " + results_path + ", " + std::to_string(todo.size()) +
            " to run on " + std::to_string(jobs) + (jobs == 1 ? " thread" : " threads"));
  }

  // ---- The runs: worker threads take the next run; the main thread draws the progress. ----
  std::atomic<std::size_t> next{0}, finished{0}, errors{0}, written{0}, interrupted_runs{0};
  std::atomic<unsigned> active{0};  // workers still running
  std::atomic<bool> io_failed{false};
  std::mutex done_mutex;
  std::condition_variable done_cv;
  const FramesMode frames_mode = *frames;
  const bool per_run_files = frames_mode != FramesMode::None || o.keep_runs;

  // Returns false for a run cut short by SIGINT/SIGTERM.
  auto execute = [&](const SweepRun& r) -> bool {
    const Model model = compile(load_scenario_file_with_planners(
        o.scenario, overrides_of(r.params, r.seed, frames_name)));  // InputError: a bad combination
    std::unique_ptr<Planner> planner = make_scenario_planner(model);
    Simulation sim(model, std::move(planner));
    json summary;
    if (per_run_files) {
      // force: a folder left by a run whose line never made it is replaced.
      OutputOptions oo =
          output_options(model.spec.output, {}, (fs::path(o.out_dir) / "runs" / r.id).string(), true, o.version);
      if (frames_mode != FramesMode::None) oo.frame_writer = o.make_frame_writer(model);
      summary = run_and_write(sim, oo);
    } else {
      sim.run();
      const OutputOptions nothing_written;  // frames none, no lattice dumps
      summary = summary_json(sim, o.version, &nothing_written);
    }
    // A run cut short by SIGINT/SIGTERM is not a result: it is not written and runs again on resume.
    if (summary.value("outcome", "") == "interrupted") return false;
    appender->append(result_line(r, summary, identity.line_sha));
    ++written;
    check_run(r, summary, model.spec.expect);
    return true;
  };
  // Workers numbered `allowed` and up stop before their next run: when the system refuses a
  // thread, half of those made go on and the others leave (their stacks with them), so the runs
  // are not left without memory by the threads that exhausted it.
  std::atomic<unsigned> allowed{jobs};
  auto worker = [&](unsigned k) {
    for (;;) {
      // After SIGINT/SIGTERM no new run starts; the running ones end at their next step.
      if (io_failed || interrupt_requested() || k >= allowed) break;
      const std::size_t i = next++;
      if (i >= todo.size()) break;
      bool cut_short = false, counted = false;
      // Nothing may leave a worker thread (std::terminate): when memory runs out even a handler's
      // message can throw, so the run is then counted as failed with a message of no allocation.
      try {
        const SweepRun r = grid.run(todo[i]);
        try {
          cut_short = !execute(r);
        } catch (const InputError& e) {
          ++bad_combinations;
          counted = true;
          message("dmiasim sweep: " + std::string(e.what()) + " (combination " + describe(r.params) + ")");
        } catch (const SweepIoError& e) {
          io_failed = true;
          ++errors;
          counted = true;
          message("dmiasim sweep: " + std::string(e.what()));
        } catch (const OutputError& e) {
          ++errors;
          counted = true;
          message("dmiasim sweep: run " + r.id + " (" + describe(r.params) + ", seed " + std::to_string(r.seed) +
                  "): " + e.what());
        } catch (const std::exception& e) {
          ++errors;
          counted = true;
          message("dmiasim sweep: run " + r.id + " (" + describe(r.params) + ", seed " + std::to_string(r.seed) +
                  "): internal error: " + e.what());
        }
      } catch (...) {
        if (!counted) ++errors;
        static constexpr char kText[] = "dmiasim sweep: a run failed and memory ran out while reporting it\n";
        std::fwrite(kText, 1, sizeof kText - 1, stderr);
      }
      ++finished;
      if (cut_short) ++interrupted_runs;  // after finished: a reader of both never sees more cut than finished
      done_cv.notify_all();
    }
    --active;
    done_cv.notify_all();
  };

  const auto t0 = Clock::now();
  auto progress_text = [&](bool as_bar) {
    const std::size_t cut = interrupted_runs;  // read first (it is incremented after finished)
    const std::size_t n = finished - cut, total = todo.size();  // a cut-short run is not done
    const std::size_t failed = errors + check_failures;
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
    // Built with append(): GCC 12 gives a -Wrestrict false positive on `"..." + str` chains here.
    std::string eta;
    if (n == total) {
      eta.append("done in ").append(duration_text(elapsed_s));
    } else {
      eta.append("ETA ").append(n > 0 ? duration_text(elapsed_s / static_cast<double>(n) * static_cast<double>(total - n)) : "--");
    }
    std::string text;
    if (!as_bar) {
      text.append("sweep: ").append(std::to_string(n)).append("/").append(std::to_string(total)).append(" runs done, ");
      text.append(std::to_string(failed)).append(" failed, ").append(eta);
      return text;
    }
    constexpr std::size_t kWidth = 30;
    const std::size_t filled = total == 0 ? kWidth : n * kWidth / total;
    text.append("[").append(filled, '#').append(kWidth - filled, '.').append("] ").append(std::to_string(n)).append("/");
    text.append(std::to_string(total)).append(" runs, ").append(std::to_string(failed)).append(" failed, ").append(eta);
    return text;
  };

  // From the first thread on, nothing may leave this function before every thread is joined (a
  // joinable std::thread destroyed is std::terminate): the room for them is made first, and what
  // the main thread prints while they run may fail without leaving.
  std::vector<std::thread> threads;
  threads.reserve(jobs);
  active = todo.empty() ? 0u : jobs;
  for (unsigned t = 0; t < jobs && !todo.empty(); ++t) {
    try {
      threads.emplace_back(worker, t);
    } catch (const std::exception& e) {
      // The system refused another thread (ulimit -u, memory: std::system_error, or bad_alloc for
      // its state): go on with half of those that exist, the others end after their current run.
      active -= jobs - t;
      const unsigned keep = std::max(1u, t / 2);
      allowed = keep;
      try {
        message("dmiasim sweep: could create only " + std::to_string(t) + " of " + std::to_string(jobs) +
                " worker threads (" + e.what() + ")" +
                (t > 0 ? "; going on with " + std::to_string(std::min(keep, t)) + " to leave memory to the runs" : ""));
      } catch (...) {
      }
      for (unsigned k = keep; k < t; ++k) threads[k].join();
      if (keep < t) threads.resize(keep);
      break;
    }
  }
  if (threads.empty() && !todo.empty()) {
    err << "dmiasim sweep: no worker thread could be created; nothing ran\n";
    return kExitInternal;
  }
  {
    // Lines style: one line per tenth of the runs (and at least every progress_every_s seconds
    // while something changed), so a log file stays short whatever the sweep's size.
    const std::size_t line_every = std::max<std::size_t>(1, (todo.size() + 9) / 10);
    std::size_t last_line_runs = 0;
    auto last_line = Clock::now();
    auto draw_progress = [&] {
      if (bar) {
        std::lock_guard<std::mutex> elock(err_mutex);
        err << "\r\033[K" << progress_text(true);
        err.flush();
      } else if (o.progress == ProgressStyle::Lines) {
        const std::size_t n = finished;
        const bool step = n / line_every > last_line_runs / line_every && n < todo.size();
        const bool slow = n != last_line_runs &&
                          std::chrono::duration<double>(Clock::now() - last_line).count() >= o.progress_every_s;
        if (step || slow) {
          last_line_runs = n;
          last_line = Clock::now();
          message(progress_text(false));
        }
      }
    };
    std::unique_lock<std::mutex> lock(done_mutex);
    while (active > 0) {
      done_cv.wait_for(lock, std::chrono::milliseconds(bar ? 200 : 100));
      try {
        draw_progress();
      } catch (...) {  // a progress line that cannot be built (memory ran out) is skipped
      }
    }
  }
  for (std::thread& t : threads) t.join();
  const bool interrupted = interrupt_requested();
  if (bar) {
    err << "\r\033[K" << progress_text(true) << "\n";
  } else if (o.progress == ProgressStyle::Lines) {
    err << progress_text(false) << "\n";
  }
  err.flush();

  if (interrupted) {
    // Always said, even with --quiet: the sweep is incomplete and the user should know how to go on.
    err << "dmiasim sweep: interrupted by " << (interrupt_signal() == SIGTERM ? "SIGTERM" : "SIGINT") << "; "
        << written << " runs written, " << (todo.size() - written - errors) << " left (" << interrupted_runs
        << " stopped mid-run, not written); run the same command again to resume\n";
    err.flush();
  }
  if (o.progress != ProgressStyle::None) {
    out << "sweep: " << written << (written == 1 ? " run" : " runs") << " written, " << skipped << " skipped (already done), "
        << errors << (errors == 1 ? " error, " : " errors, ") << check_failures << " failed --check";
    if (bad_combinations > 0) out << ", " << bad_combinations << " bad combinations";
    out << "; results in " << results_path << "\n";
    out.flush();
  }
  if (interrupted) return interrupt_exit_code();
  if (io_failed || errors > 0) return kExitInternal;
  if (bad_combinations > 0) return kExitBadInput;
  if (check_failures > 0) return kExitCheckFailed;
  return kExitOk;
}

}  // namespace dmiasim

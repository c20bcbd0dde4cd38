#include "sweep/sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "core/interrupt.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "sim/compare.h"
#include "sim/expect.h"
#include "sim/sha256.h"
#include "sim/simulation.h"
#include "sweep/results.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::optional<FramesMode> parse_frames(const std::string& s) {
  if (s.empty() || s == "none") return FramesMode::None;
  if (s == "events") return FramesMode::Events;
  if (s == "every") return FramesMode::Every;
  return std::nullopt;
}

Overrides overrides_of(const Params& params, std::uint64_t seed) {
  Overrides o(params.begin(), params.end());
  o.emplace_back("seed", std::to_string(seed));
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

/// DIR/sweep.json names the scenario (and its SHA-256) a folder's results belong to, so a
/// resume with another scenario is refused instead of mixing results.
int check_manifest(const std::string& dir, const std::string& scenario, std::ostream& err) {
  const std::string path = (fs::path(dir) / "sweep.json").string();
  const std::string sha = sha256_hex(file_text(scenario));
  std::error_code ec;
  if (fs::exists(path, ec)) {
    const json m = json::parse(file_text(path), nullptr, false);
    if (m.is_object() && m.value("scenario_sha256", "") != sha) {
      err << "dmiasim sweep: " << dir << " holds results of another scenario (" << m.value("scenario", "?")
          << ", different contents); give this sweep its own --out\n";
      return kExitBadInput;
    }
    if (m.is_object()) return kExitOk;
  }
  const json m = {{"scenario", scenario}, {"scenario_sha256", sha}};
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << m.dump(2) << "\n";
  out.close();
  if (!out) {
    err << "dmiasim sweep: cannot write " << path << "\n";
    return kExitInternal;
  }
  return kExitOk;
}

}  // namespace

std::string result_line(const SweepRun& run, const json& summary) {
  const json line = {{"run_id", run.id}, {"params", params_json(run.params)}, {"seed", run.seed}, {"summary", summary}};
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
  std::vector<ExpectSpec> expects;  // per combination (an expect: block does not depend on the seed)
  const std::optional<FramesMode> frames = parse_frames(o.frames);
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
  const std::vector<Params> combos = combinations(axes);
  for (const Params& p : combos) {
    try {
      // The first seed stands for all: a seed is a plain integer and cannot make a spec invalid.
      const Model model = compile(load_scenario_file(o.scenario, overrides_of(p, seeds.empty() ? 0 : seeds.front())));
      if (seeds.empty()) seeds.push_back(model.spec.seed);
      if (!make_scenario_planner(model)) {
        err << "dmiasim sweep: " << o.scenario << ": planner.algorithm: planner '" << model.spec.planner.algorithm
            << "' is not built into this dmiasim (combination " << describe(p) << ")\n";
        return kExitBadInput;
      }
      expects.push_back(model.spec.expect);
    } catch (const InputError& e) {
      err << "dmiasim sweep: " << e.what() << (combos.size() > 1 ? " (combination " + describe(p) + ")" : "") << "\n";
      return kExitBadInput;
    }
  }

  std::vector<SweepRun> runs = expand(axes, seeds);
  const std::size_t sweep_total = runs.size();
  std::erase_if(runs, [&](const SweepRun& r) { return !shard.contains(r.index); });
  const std::size_t shard_total = runs.size();

  // ---- The folder, the manifest, what is already done, the lock. ----
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) {
    err << "dmiasim sweep: cannot create " << o.out_dir << ": " << ec.message() << "\n";
    return kExitInternal;
  }
  if (const int rc = check_manifest(o.out_dir, o.scenario, err); rc != kExitOk) return rc;
  const std::string results_path = (fs::path(o.out_dir) / "results.jsonl").string();
  std::unique_ptr<ResultsAppender> appender;
  try {
    appender = std::make_unique<ResultsAppender>(results_path, o.fsync);
  } catch (const SweepIoError& e) {
    err << "dmiasim sweep: " << e.what() << "\n";
    return kExitInternal;
  }
  const ResultsScan& done_scan = appender->existing();
  if (done_scan.truncated_tail) {
    err << "dmiasim sweep: " << results_path << ": dropped an incomplete last line (an interrupted run); it runs again\n";
  }
  for (std::size_t line : done_scan.bad_lines) {
    err << "dmiasim sweep: " << results_path << ":" << line << ": not a result line; ignored\n";
  }

  std::atomic<std::size_t> check_failures{0};
  std::mutex err_mutex;  // workers' messages and the progress share stderr
  const bool bar = o.progress == ProgressStyle::Bar;
  auto message = [&](const std::string& text) {
    std::lock_guard<std::mutex> lock(err_mutex);
    err << (bar ? "\r\033[K" : "") << text << "\n";
    err.flush();
  };
  auto check_run = [&](const SweepRun& r, const json& summary) {
    if (!o.check) return;
    const std::vector<std::string> failures = check_summary(expects[r.combination], summary);
    if (failures.empty()) return;
    ++check_failures;
    for (const std::string& f : failures) message("check: run " + r.id + " (" + describe(r.params) + ", seed " + std::to_string(r.seed) + "): " + f);
  };

  std::map<std::string, const json*> done_by_id;
  for (const json& rec : done_scan.records) done_by_id.emplace(rec["run_id"].get<std::string>(), &rec);
  std::vector<const SweepRun*> todo;
  std::size_t skipped = 0;
  for (const SweepRun& r : runs) {
    const auto it = done_by_id.find(r.id);
    if (it == done_by_id.end()) {
      todo.push_back(&r);
      continue;
    }
    ++skipped;
    // A resumed run is checked from its stored summary.
    if (o.check && it->second->contains("summary")) check_run(r, (*it->second)["summary"]);
  }
  const unsigned jobs = static_cast<unsigned>(std::min<std::size_t>(o.jobs, std::max<std::size_t>(todo.size(), 1)));
  if (o.progress != ProgressStyle::None) {
    message("sweep: " + std::to_string(sweep_total) + " runs" +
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
    const Model model = compile(load_scenario_file(o.scenario, overrides_of(r.params, r.seed)));
    std::unique_ptr<Planner> planner = make_scenario_planner(model);
    Simulation sim(model, std::move(planner));
    json summary;
    if (per_run_files) {
      OutputOptions oo;
      oo.dir = (fs::path(o.out_dir) / "runs" / r.id).string();
      oo.force = true;  // a folder left by a run whose line never made it is replaced
      oo.frames = frames_mode;
      oo.dump_lattice = false;
      oo.version = o.version;
      if (frames_mode != FramesMode::None) oo.frame_writer = o.make_frame_writer(model);
      summary = run_and_write(sim, oo);
    } else {
      sim.run();
      summary = summary_json(sim, o.version);
    }
    // A run cut short by SIGINT/SIGTERM is not a result: it is not written and runs again on resume.
    if (summary.value("outcome", "") == "interrupted") return false;
    appender->append(result_line(r, summary));
    ++written;
    check_run(r, summary);
    return true;
  };
  auto worker = [&] {
    for (;;) {
      // After SIGINT/SIGTERM no new run starts; the running ones end at their next step.
      if (io_failed || interrupt_requested()) break;
      const std::size_t i = next++;
      if (i >= todo.size()) break;
      const SweepRun& r = *todo[i];
      bool cut_short = false;
      try {
        cut_short = !execute(r);
      } catch (const SweepIoError& e) {
        io_failed = true;
        ++errors;
        message("dmiasim sweep: " + std::string(e.what()));
      } catch (const OutputError& e) {
        ++errors;
        message("dmiasim sweep: run " + r.id + " (" + describe(r.params) + ", seed " + std::to_string(r.seed) + "): " + e.what());
      } catch (const std::exception& e) {
        ++errors;
        message("dmiasim sweep: run " + r.id + " (" + describe(r.params) + ", seed " + std::to_string(r.seed) +
                "): internal error: " + e.what());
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

  std::vector<std::thread> threads;
  active = todo.empty() ? 0u : jobs;
  for (unsigned t = 0; t < jobs && !todo.empty(); ++t) threads.emplace_back(worker);
  {
    // Lines style: one line per tenth of the runs (and at least every progress_every_s seconds
    // while something changed), so a log file stays short whatever the sweep's size.
    const std::size_t line_every = std::max<std::size_t>(1, (todo.size() + 9) / 10);
    std::size_t last_line_runs = 0;
    auto last_line = Clock::now();
    std::unique_lock<std::mutex> lock(done_mutex);
    while (active > 0) {
      done_cv.wait_for(lock, std::chrono::milliseconds(bar ? 200 : 100));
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
    out << "sweep: " << written << " runs written, " << skipped << " skipped (already done), " << errors << " errors, "
        << check_failures << " failed --check; results in " << results_path << "\n";
    out.flush();
  }
  if (interrupted) return interrupt_exit_code();
  if (io_failed || errors > 0) return kExitInternal;
  if (check_failures > 0) return kExitCheckFailed;
  return kExitOk;
}

}  // namespace dmiasim

#include "app/sweep_command.h"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "app/run_command.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "sweep/sweep.h"
#ifdef DMIASIM_HAVE_RENDER
#include "render/frame_renderer.h"
#endif

#ifndef DMIASIM_VERSION
#define DMIASIM_VERSION "0.0.0"
#endif

namespace dmiasim {

int run_sweep_command(const SweepCommandOptions& c, std::ostream& out, std::ostream& err) {
  SweepOptions o;
  o.scenario = c.scenario;
  o.sets = c.sets;
  o.seeds = c.seeds;
  o.jobs = c.jobs != 0 ? c.jobs : std::max(1u, std::thread::hardware_concurrency());
  o.out_dir = c.out_dir;
  o.shard = c.shard;
  o.frames = c.frames;
  o.keep_runs = c.keep_runs;
  o.check = c.check;
  o.fsync = c.fsync;
  o.version = DMIASIM_VERSION;
  if (c.quiet) {
    o.progress = ProgressStyle::None;
  } else {
    o.progress = ::isatty(STDERR_FILENO) != 0 ? ProgressStyle::Bar : ProgressStyle::Lines;
  }
#ifdef DMIASIM_HAVE_RENDER
  o.make_frame_writer = [](const Model& model) -> FrameWriter {
    // One OSMesa context at a time: context creation sets the environment, and frames are a
    // debugging aid, so serialising them costs nothing that matters.
    static std::mutex render_mutex;
    std::lock_guard<std::mutex> lock(render_mutex);
    std::shared_ptr<FrameRenderer> renderer = make_frame_renderer(model, frame_size(model, model.spec.output));
    return [renderer](const Snapshot& snap, const std::string& path) {
      std::lock_guard<std::mutex> draw_lock(render_mutex);
      renderer->write_png(snap, path);
    };
  };
#endif
  // SIGINT/SIGTERM: no new run starts, running ones stop at their next step and are not written,
  // results.jsonl stays complete, the exit code is 130/143 (run_sweep returns it).
  install_interrupt_handlers();
  try {
    return run_sweep(o, out, err);
#ifdef DMIASIM_HAVE_RENDER
  } catch (const RenderError& e) {
    err << "dmiasim sweep: renderer: " << e.what() << "\n";
    return kExitInternal;
#endif
  } catch (const std::exception& e) {
    err << "dmiasim sweep: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

void add_sweep_command(CLI::App& app, std::function<int()>& action) {
  auto opts = std::make_shared<SweepCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run a scenario over the cross product of --set value lists and seeds; one JSON line per run");
  cmd->add_option("scenario", opts->scenario, "Scenario file (YAML)")->required();
  cmd->add_option("--set", opts->sets,
                  "KEY.PATH=V1,V2,... (repeatable; commas inside [] or {} do not split, e.g. robot.goal=[5,6],[7,8])");
  cmd->add_option("--seeds", opts->seeds, "Seeds: 1-20, 1,3,5 or mixes (default: the scenario's seed)");
  cmd->add_option("-j,--jobs", opts->jobs, "Worker threads, 1 to 1024 (default: one per hardware thread)")
      ->check(whole_number_validator())
      ->check(CLI::Range(1u, 1024u));
  cmd->add_option("--out", opts->out_dir, "Sweep folder: results.jsonl, sweep.json, runs/")->required();
  cmd->add_option("--shard", opts->shard, "K/N: run only the runs whose index % N == K-1 (1-based K)");
  cmd->add_option("--frames", opts->frames, "PNG frames per run under DIR/runs/<run-id>/: none, events or every (default none)")
      ->check(CLI::IsMember({"none", "events", "every"}));
  cmd->add_flag("--keep-runs", opts->keep_runs, "Write each run's files (summary, events, trajectory) under DIR/runs/<run-id>/");
  cmd->add_flag("--check", opts->check, "Check each run against the scenario's expect: block; exit 1 if one fails");
  cmd->add_flag("--fsync", opts->fsync, "fsync results.jsonl after every line");
  cmd->add_flag("-q,--quiet", opts->quiet, "No progress and no closing line; only errors");
  cmd->footer(
      "Rerunning the same command resumes: runs already in DIR/results.jsonl are skipped.\n"
      "Exit codes: 0 ok, 1 a --check expectation failed, 2 bad input, 3 I/O or internal error,\n"
      "130/143 interrupted by SIGINT/SIGTERM (results.jsonl stays complete; rerun to resume).");
  cmd->callback([opts, &action] { action = [opts] { return run_sweep_command(*opts, std::cout, std::cerr); }; });
}

}  // namespace dmiasim

#include "app/run_command.h"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>

#include "core/error.h"
#include "core/interrupt.h"
#include "model/model.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "sim/expect.h"
#include "sim/outputs.h"
#include "sim/simulation.h"
#ifdef DMIASIM_HAVE_RENDER
#include "render/frame_renderer.h"
#endif

#ifndef DMIASIM_VERSION
#define DMIASIM_VERSION "0.0.0"
#endif

namespace dmiasim {
namespace {

std::string joined_planners() {
  std::string s;
  for (const auto& n : planner_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// `run` with frames on a terminal: one line on stderr, redrawn in place at most 10 times a
/// second, ended with a newline. Not on a terminal (a log, a pipe) it prints nothing.
class FrameProgress {
 public:
  FrameProgress(bool on, long max_steps) : on_(on && ::isatty(STDERR_FILENO) != 0), max_steps_(max_steps) {}
  ~FrameProgress() { end(); }
  /// Ends the redrawn line, so that what follows starts on a line of its own.
  void end() {
    if (drawn_) std::fputc('\n', stderr);
    drawn_ = false;
  }
  void frame(long step) {
    ++frames_;
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    drawn_ = true;
    std::fprintf(stderr, "\rdmiasim run: step %ld of at most %ld, %ld frame%s\033[K", step, max_steps_, frames_,
                 frames_ == 1 ? "" : "s");
    std::fflush(stderr);
  }

 private:
  bool on_;
  long max_steps_;
  long frames_ = 0;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace

int run_scenario(const RunOptions& o) {
  // Everything that can be bad input is checked before any folder is created.
  Overrides overrides;
  if (!o.planner.empty()) overrides.emplace_back("planner.algorithm", o.planner);
  if (o.seed) overrides.emplace_back("seed", std::to_string(*o.seed));
  if (o.max_steps) overrides.emplace_back("max_steps", std::to_string(*o.max_steps));
  // Frame size: validated like output.frame_width_px / output.pixels_per_cell in the file. A
  // width alone also clears the file's pixels_per_cell, which would otherwise win.
  if (o.frame_width_px && !o.pixels_per_cell) overrides.emplace_back("output.pixels_per_cell", "0");
  if (o.frame_width_px) overrides.emplace_back("output.frame_width_px", std::to_string(*o.frame_width_px));
  if (o.pixels_per_cell) overrides.emplace_back("output.pixels_per_cell", std::to_string(*o.pixels_per_cell));
  for (const std::string& kv : o.sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "dmiasim run: --set " << kv << ": expected KEY.PATH=VALUE\n";
      return kExitBadInput;
    }
    overrides.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  // --frames and --dump-lattice are ordinary overrides of the output section, so the effective
  // scenario in summary.json says what the run wrote. They come after the --set list and so win
  // over a --set of the same key.
  if (!o.frames.empty()) overrides.emplace_back("output.frames", o.frames);
  if (o.dump_lattice) overrides.emplace_back("output.dump_lattice", "true");

  std::unique_ptr<Model> model;
  try {
    // --planner may name a registered planner (a plugin), which the loader does not know.
    model = std::make_unique<Model>(compile(load_scenario_file_with_planners(o.scenario, overrides)));
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  const ScenarioSpec& spec = model->spec;
  if (!o.quiet) {
    for (const std::string& w : spec.warnings) std::cerr << "warning: " << w << "\n";
  }

  const FramesMode frames = spec.output.frames;
#ifndef DMIASIM_HAVE_RENDER
  if (frames != FramesMode::None) {
    std::cerr << "dmiasim run: frames '" << frames_mode_name(frames)
              << "' need the renderer, which this build lacks (configure with DMIASIM_WITH_RENDER=ON and "
                 "OSMesa installed); use --frames none\n";
    return kExitBadInput;
  }
#endif

  std::unique_ptr<Planner> planner = make_scenario_planner(*model);
  if (!planner) {
    std::cerr << spec.source_file << ": planner.algorithm: planner '" << spec.planner.algorithm
              << "' is not built into this dmiasim; use one of: " << joined_planners() << "\n";
    return kExitBadInput;
  }

  // The folder is checked before the run (a file is never replaced, "res/" means "res"), and
  // RunWriter checks it again when it moves the finished run into place.
  std::string out_dir;
  try {
    out_dir = checked_output_dir(o.out_dir.empty() ? default_output_dir(spec) : o.out_dir, o.force, "summary.json");
  } catch (const OutputError& e) {
    std::cerr << "dmiasim run: " << e.what() << "\n";
    return kExitBadInput;
  }

  try {
    OutputOptions oo = output_options(spec.output, {}, out_dir, o.force, DMIASIM_VERSION);
    FrameProgress progress(frames != FramesMode::None && !o.quiet, spec.max_steps);
#ifdef DMIASIM_HAVE_RENDER
    // None at all when frames are none. PNGs are encoded and written on a second thread.
    std::unique_ptr<FramePipeline> renderer;
    if (frames != FramesMode::None) {
      renderer = make_frame_pipeline(*model, frame_size(*model, spec.output));
      oo.frame_writer = [&renderer, &progress](const Snapshot& snap, const std::string& path) {
        renderer->submit(snap, path);
        progress.frame(snap.step);
      };
      oo.frame_sync = [&renderer] { renderer->finish(); };
    }
#endif
    Simulation sim(*model, std::move(planner));
    // From here SIGINT/SIGTERM end the run after the current step with outcome "interrupted";
    // the outputs are still finished and moved into place, and the exit code is 128 + signal.
    install_interrupt_handlers();
    const nlohmann::json summary = run_and_write(sim, oo);
    progress.end();

    const SimState& s = sim.state();
    if (!o.quiet) {
      std::printf("%s: %s after %ld %s (%.2f s), %ld %s, %ld %s, F = %g; output in %s\n",
                  display_name(spec.name).c_str(), std::string(to_string(s.outcome)).c_str(), s.step,
                  s.step == 1 ? "step" : "steps", s.time_s, s.replans, s.replans == 1 ? "replan" : "replans",
                  s.collisions_total, s.collisions_total == 1 ? "collision" : "collisions", s.executed.total,
                  display_name(out_dir).c_str());
    }
    // Why a run ended early (no_path before the first step, a physics error): always said.
    if (!s.outcome_reason.empty()) std::fprintf(stderr, "dmiasim run: %s: %s\n", std::string(to_string(s.outcome)).c_str(), s.outcome_reason.c_str());
    if (s.outcome == Outcome::Error) {
      // The outputs so far are in place; the run could not go on.
      std::fflush(stdout);
      return kExitInternal;
    }
    if (s.outcome == Outcome::PlannerError) {  // a registered planner threw; the outputs are kept
      std::cerr << "dmiasim run: " << s.error << " (outputs so far in " << out_dir << ")\n";
      return kExitInternal;
    }
    if (s.outcome == Outcome::Interrupted) {
      if (o.check) std::printf("check: not run, the run was interrupted\n");
      std::fflush(stdout);
      return interrupt_exit_code();
    }
    if (o.check) {
      const ExpectReport rep = check_expectations(spec.expect, run_result_from_summary(summary));
      for (const std::string& f : rep.failures) std::printf("%s\n", f.c_str());
      if (!rep.ok()) {
        std::printf("check: %zu of %d expectations failed\n", rep.failures.size(), rep.checked);
        std::fflush(stdout);
        return kExitCheckFailed;
      }
      std::printf("check: %d %s passed\n", rep.checked, rep.checked == 1 ? "expectation" : "expectations");
    }
    std::fflush(stdout);
    return kExitOk;
  } catch (const OutputError& e) {
    std::cerr << "dmiasim run: " << e.what() << "\n";
    return kExitInternal;
#ifdef DMIASIM_HAVE_RENDER
  } catch (const RenderError& e) {
    std::cerr << "dmiasim run: renderer: " << e.what() << "\n";
    return kExitInternal;
#endif
  } catch (const std::exception& e) {
    std::cerr << "dmiasim run: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

CLI::Validator whole_number_validator() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
          return "expected a whole number >= 0 written with digits only, got '" + s + "'";
        }
        std::uint64_t v = 0;  // and no silent wrap past 2^64 - 1 either
        const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
        if (res.ec != std::errc() || res.ptr != s.data() + s.size()) {
          return "'" + s + "' is too large (at most 18446744073709551615)";
        }
        return "";
      },
      "UINT");
}

void add_run_command(CLI::App& app, std::function<int()>& action) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Simulate one scenario and write its outputs");
  run->add_option("scenario", opts->scenario, "Scenario file (YAML)")->required();
  run->add_option("--out", opts->out_dir, "Output folder (default out/<scenario name>)");
  run->add_flag("--force", opts->force, "Replace the output folder if it exists");
  run->add_option("--planner", opts->planner, "Override planner.algorithm (" + joined_planners() + ")");
  // Integers are checked as typed before CLI11 converts them: "-1" must not wrap to 2^64 - 1.
  run->add_option("--seed", opts->seed, "Override the scenario seed")->check(whole_number_validator());
  run->add_option("--max-steps", opts->max_steps, "Override max_steps")->check(whole_number_validator());
  run->add_option("--frames", opts->frames, "PNG frames: none, events or every (default: output.frames)")
      ->check(CLI::IsMember({"none", "events", "every"}));
  run->add_option("--frame-width", opts->frame_width_px, "Frame width in px (output.frame_width_px)")
      ->check(whole_number_validator());
  run->add_option("--pixels-per-cell", opts->pixels_per_cell,
                  "Frame width as pixels per lattice cell (output.pixels_per_cell; wins over --frame-width)")
      ->check(whole_number_validator());
  run->add_flag("--dump-lattice", opts->dump_lattice, "Write the lattice as PGM at every planning event");
  run->add_flag("--check", opts->check, "Check the scenario's expect: block; exit 1 if one fails");
  run->add_option("--set", opts->sets, "Override any scenario key: KEY.PATH=VALUE (repeatable)");
  run->add_flag("-q,--quiet", opts->quiet, "Print only errors and check results");
  run->callback([opts, &action] { action = [opts] { return run_scenario(*opts); }; });
}

}  // namespace dmiasim

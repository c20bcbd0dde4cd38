#include "app/run_command.h"

#include <CLI/CLI.hpp>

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

std::optional<FramesMode> parse_frames(const std::string& s) {
  if (s == "none") return FramesMode::None;
  if (s == "events") return FramesMode::Events;
  if (s == "every") return FramesMode::Every;
  return std::nullopt;
}

std::string joined_planners() {
  std::string s;
  for (const auto& n : planner_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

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

  std::unique_ptr<Model> model;
  try {
    model = std::make_unique<Model>(compile(load_scenario_file(o.scenario, overrides)));
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  const ScenarioSpec& spec = model->spec;

  FramesMode frames = spec.output.frames;
  if (!o.frames.empty()) {
    const auto f = parse_frames(o.frames);
    if (!f) {
      std::cerr << "dmiasim run: --frames " << o.frames << ": expected none, events or every\n";
      return kExitBadInput;
    }
    frames = *f;
  }
#ifndef DMIASIM_HAVE_RENDER
  if (frames != FramesMode::None) {
    std::cerr << "dmiasim run: frames '" << (frames == FramesMode::Every ? "every" : "events")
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

  const std::string out_dir = o.out_dir.empty() ? default_output_dir(spec) : o.out_dir;
  std::error_code ec;
  if (std::filesystem::exists(out_dir, ec) && !o.force) {
    std::cerr << "dmiasim run: " << out_dir << " exists; use --force to replace it\n";
    return kExitBadInput;
  }

  try {
    OutputOptions oo;
    oo.dir = out_dir;
    oo.force = o.force;
    oo.frames = frames;
    oo.dump_lattice = o.dump_lattice || spec.output.dump_lattice;
    oo.version = DMIASIM_VERSION;
#ifdef DMIASIM_HAVE_RENDER
    std::unique_ptr<FrameRenderer> renderer;  // none at all when frames are none
    if (frames != FramesMode::None) {
      renderer = make_frame_renderer(*model, frame_size(*model, spec.output));
      oo.frame_writer = [&renderer](const Snapshot& snap, const std::string& path) { renderer->write_png(snap, path); };
    }
#endif
    Simulation sim(*model, std::move(planner));
    // From here SIGINT/SIGTERM end the run after the current step with outcome "interrupted";
    // the outputs are still finished and moved into place, and the exit code is 128 + signal.
    install_interrupt_handlers();
    const nlohmann::json summary = run_and_write(sim, oo);

    const SimState& s = sim.state();
    if (!o.quiet) {
      std::printf("%s: %s after %ld steps (%.2f s), %ld replans, %zu collisions, F = %g; output in %s\n",
                  spec.name.c_str(), std::string(to_string(s.outcome)).c_str(), s.step, s.time_s, s.replans,
                  s.collisions.size(), s.executed.total, out_dir.c_str());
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
      std::printf("check: %d expectations passed\n", rep.checked);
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

void add_run_command(CLI::App& app, std::function<int()>& action) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Simulate one scenario and write its outputs");
  run->add_option("scenario", opts->scenario, "Scenario file (YAML)")->required();
  run->add_option("--out", opts->out_dir, "Output folder (default out/<scenario name>)");
  run->add_flag("--force", opts->force, "Replace the output folder if it exists");
  run->add_option("--planner", opts->planner, "Override planner.algorithm (" + joined_planners() + ")");
  run->add_option("--seed", opts->seed, "Override the scenario seed");
  run->add_option("--max-steps", opts->max_steps, "Override max_steps");
  run->add_option("--frames", opts->frames, "PNG frames: none, events or every (default: output.frames)")
      ->check(CLI::IsMember({"none", "events", "every"}));
  run->add_option("--frame-width", opts->frame_width_px, "Frame width in px (output.frame_width_px)");
  run->add_option("--pixels-per-cell", opts->pixels_per_cell,
                  "Frame width as pixels per lattice cell (output.pixels_per_cell; wins over --frame-width)");
  run->add_flag("--dump-lattice", opts->dump_lattice, "Write the lattice as PGM at every planning event");
  run->add_flag("--check", opts->check, "Check the scenario's expect: block; exit 1 if one fails");
  run->add_option("--set", opts->sets, "Override any scenario key: KEY.PATH=VALUE (repeatable)");
  run->add_flag("-q,--quiet", opts->quiet, "Print only errors and check results");
  run->callback([opts, &action] { action = [opts] { return run_scenario(*opts); }; });
}

}  // namespace dmiasim

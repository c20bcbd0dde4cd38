// Frames per second of the renderer on one core (LP_NUM_THREADS=0): a 64 x 64 lattice with 20
// obstacles at 800 and 1600 px wide. Frame = build scene + draw + readback + text + PNG encode.
// Targets: >= 200 fps at 800 on one core (BM_Frame/800/3: feathered edges, what
// `dmiasim run --frames every` draws); `--frames every` on fig7 at 800 px >= 250 frames per wall
// second end to end on 2 cores (BM_DmiasimRunFig7: the binary itself; BM_Fig7Run/2 is the same
// pipeline in-process, 500 steps). Run: build/<dir>/bench/render_bench
// Rates ("fps") are per CPU second of this process, i.e. on one core, so that a busy shared
// machine does not hide the cost; the second argument is the AntiAlias (0 none, 1 4x MSAA,
// 2 2x supersampling, 3 feathered edges: the default).
#include <benchmark/benchmark.h>

#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "model/model.h"
#include "planner/factory.h"
#include "render/image/png.h"
#include "render/offscreen.h"
#include "render/samples/samples.h"
#include "render/scene/scene.h"
#include "render/scene/tessellate.h"
#include "scenario/loader.h"
#include "sim/outputs.h"
#include "sim/simulation.h"

namespace dmiasim {
namespace {

const samples::SampleFrame& frame() {
  static const samples::SampleFrame f = samples::cluttered(64, 64, 20, 1);
  return f;
}

FrameSize size_for(int width_px) {
  OutputSpec out;
  out.frame_width_px = width_px;
  return frame_size(frame().model, out);
}

/// Minor page faults of the process so far (memory the system hands out afresh, e.g. after a
/// buffer was returned to it and allocated again).
long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

double per_frame(long faults, const benchmark::State& state) {
  return state.iterations() > 0 ? static_cast<double>(faults) / static_cast<double>(state.iterations()) : 0.0;
}

AntiAlias aa_of(std::int64_t i) { return static_cast<AntiAlias>(i); }

void label(benchmark::State& state, FrameSize size, AntiAlias aa) {
  state.SetLabel(std::to_string(size.width_px) + "x" + std::to_string(size.height_px) + " " + to_string(aa));
}

// The whole frame: scene, draw, readback, PNG encode (to memory).
void BM_Frame(benchmark::State& state) {
  const FrameSize size = size_for(static_cast<int>(state.range(0)));
  BackendOptions opt;
  opt.antialias = aa_of(state.range(1));
  const auto backend = make_osmesa_backend(opt);
  Image img;
  std::size_t bytes = 0;
  const long faults_before = minor_faults();
  for (auto _ : state) {
    render_frame(frame().model, frame().snap, size, *backend, img);
    bytes = encode_png(img).size();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["faults_per_frame"] = per_frame(minor_faults() - faults_before, state);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["png_kB"] = static_cast<double>(bytes) / 1024.0;
  label(state, size, opt.antialias);
}
BENCHMARK(BM_Frame)->ArgsProduct({{800, 1600}, {0, 1, 2, 3}})->Unit(benchmark::kMillisecond);

// The same, written to a file the way FrameRenderer::write_png does (tmp + rename).
void BM_FrameToFile(benchmark::State& state) {
  const FrameSize size = size_for(static_cast<int>(state.range(0)));
  const auto renderer = make_frame_renderer(frame().model, size);
  const std::string path = (std::filesystem::temp_directory_path() / "dmiasim_render_bench.png").string();
  const long faults_before = minor_faults();
  for (auto _ : state) renderer->write_png(frame().snap, path);
  state.counters["faults_per_frame"] = per_frame(minor_faults() - faults_before, state);
  std::remove(path.c_str());
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  label(state, size, kDefaultAntiAlias);
}
BENCHMARK(BM_FrameToFile)->Arg(800)->Arg(1600)->Unit(benchmark::kMillisecond);

// The parts: the scene stage alone, the GL part alone, the PNG encode alone.
void BM_SceneAndTessellate(benchmark::State& state) {
  const FrameSize size = size_for(static_cast<int>(state.range(0)));
  std::vector<Vertex> v;
  for (auto _ : state) {
    v.clear();
    tessellate(build_scene(frame().model, frame().snap, size), v);
    benchmark::DoNotOptimize(v.data());
  }
  state.counters["triangles"] = static_cast<double>(v.size() / 3);
}
BENCHMARK(BM_SceneAndTessellate)->Arg(800)->Unit(benchmark::kMicrosecond);

void BM_DrawAndRead(benchmark::State& state) {
  const FrameSize size = size_for(static_cast<int>(state.range(0)));
  BackendOptions opt;
  opt.antialias = aa_of(state.range(1));
  const auto backend = make_osmesa_backend(opt);
  const Scene scene = build_scene(frame().model, frame().snap, size);
  Image img;
  for (auto _ : state) {
    backend->begin(size);
    backend->draw(scene);
    backend->read(img);
    benchmark::DoNotOptimize(img.data.data());
  }
  label(state, size, opt.antialias);
}
BENCHMARK(BM_DrawAndRead)->ArgsProduct({{800, 1600}, {0, 1, 2, 3}})->Unit(benchmark::kMillisecond);

void BM_EncodePng(benchmark::State& state) {
  const FrameSize size = size_for(static_cast<int>(state.range(0)));
  const auto backend = make_osmesa_backend();
  Image img;
  render_frame(frame().model, frame().snap, size, *backend, img);
  for (auto _ : state) benchmark::DoNotOptimize(encode_png(img).size());
  label(state, size, kDefaultAntiAlias);
}
BENCHMARK(BM_EncodePng)->Arg(800)->Arg(1600)->Unit(benchmark::kMillisecond);

// A whole run as `dmiasim run` does it: scenarios/paper/fig7-crawler.yaml for 500 steps (the robot
// slowed to 0.6 m/s so that it is still on its way at step 500), with frames none (arg 0), every
// frame drawn and written on the simulation thread (arg 1), or every frame through the
// FramePipeline as `dmiasim run` does (arg 2: encoding and writing on a second thread): outputs
// through RunWriter, 800 px frames written as PNG files. Wall time (UseRealTime), CPU time of the
// whole process; "fps" is frames per wall second.
void BM_Fig7Run(benchmark::State& state) {
  const bool frames = state.range(0) != 0;
  const bool pipelined = state.range(0) == 2;
  const Model model = compile(load_scenario_file(
      std::string(DMIASIM_SOURCE_DIR) + "/scenarios/paper/fig7-crawler.yaml",
      {{"max_steps", "500"}, {"robot.speed_mps", "0.6"}}));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "dmiasim_render_bench_run";
  long steps = 0;
  std::size_t frame_files = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    state.ResumeTiming();
    std::unique_ptr<FrameRenderer> renderer;  // none when frames are off, as in the app
    std::unique_ptr<FramePipeline> pipeline;
    OutputOptions oo;
    oo.dir = dir.string();
    oo.frames = frames ? FramesMode::Every : FramesMode::None;
    if (pipelined) {
      pipeline = make_frame_pipeline(model, frame_size(model, model.spec.output));
      oo.frame_writer = [&pipeline](const Snapshot& snap, const std::string& path) { pipeline->submit(snap, path); };
      oo.frame_sync = [&pipeline] { pipeline->finish(); };
    } else if (frames) {
      renderer = make_frame_renderer(model, frame_size(model, model.spec.output));
      oo.frame_writer = [&renderer](const Snapshot& snap, const std::string& path) { renderer->write_png(snap, path); };
    }
    Simulation sim(model, make_scenario_planner(model));
    run_and_write(sim, oo);
    steps = sim.state().step;
  }
  if (frames) {
    for (const auto& e : std::filesystem::directory_iterator(dir / "frames")) frame_files += e.is_regular_file();
  }
  std::filesystem::remove_all(dir);
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["frames"] = static_cast<double>(frame_files);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(frame_files) * static_cast<double>(state.iterations()),
                                             benchmark::Counter::kIsRate);
  state.SetLabel(!frames ? "--frames none" : (pipelined ? "--frames every, pipeline" : "--frames every, one thread"));
}
BENCHMARK(BM_Fig7Run)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// The end-to-end figure, as a user gets it: the dmiasim binary (a child process) runs
// `dmiasim run scenarios/paper/fig7-crawler.yaml --frames every -q` at its default 800 px, process
// start, OSMesa loading and shader compilation included. "fps" is frames written per wall second of
// the whole run (the target: >= 250 on this 2-core machine), "fps_cpu" frames per CPU second of
// the child (user + system, both of its threads). The binary is build/<dir>/src/app/dmiasim next
// to this benchmark, or the file DMIASIM_BIN names. Run alone:
//   build/release/bench/render_bench --benchmark_filter=BM_DmiasimRunFig7 --benchmark_repetitions=5
std::string dmiasim_binary() {
  if (const char* b = std::getenv("DMIASIM_BIN"); b != nullptr && *b != '\0') return b;
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (self.parent_path().parent_path() / "src" / "app" / "dmiasim").string();
}

double child_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void BM_DmiasimRunFig7(benchmark::State& state) {
  const std::string bin = dmiasim_binary();
  if (!std::filesystem::exists(bin)) {
    state.SkipWithError(("no dmiasim binary at " + bin + " (set DMIASIM_BIN)").c_str());
    return;
  }
  const std::string scenario = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/paper/fig7-crawler.yaml";
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "dmiasim_render_bench_binary";
  std::vector<std::string> args = {bin, "run", scenario, "--frames", "every", "--out", dir.string(), "--force", "-q"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::size_t frames = 0;
  double cpu_s = 0.0;
  for (auto _ : state) {
    const double cpu0 = child_cpu_s();
    pid_t pid = 0;
    if (posix_spawn(&pid, bin.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
      state.SkipWithError("cannot start dmiasim");
      return;
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
    }
    cpu_s += child_cpu_s() - cpu0;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      state.SkipWithError("dmiasim run failed");
      return;
    }
    state.PauseTiming();
    frames = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir / "frames")) frames += e.is_regular_file();
    state.ResumeTiming();
  }
  std::filesystem::remove_all(dir);
  const double n = static_cast<double>(state.iterations());
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(frames) * n, benchmark::Counter::kIsRate);
  state.counters["fps_cpu"] = cpu_s > 0.0 ? static_cast<double>(frames) * n / cpu_s : 0.0;
  state.counters["cpu_ms"] = 1e3 * cpu_s / n;
  state.SetLabel("dmiasim run fig7-crawler --frames every (800 px), wall clock");
}
BENCHMARK(BM_DmiasimRunFig7)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace
}  // namespace dmiasim

BENCHMARK_MAIN();

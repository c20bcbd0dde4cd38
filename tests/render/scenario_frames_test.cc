// Frames of real runs through the simulation API: one golden image per paper scenario, and the
// same run twice giving byte-identical PNG files.
//
// Frames are deterministic by default: the planner's wall time (the one number that differs
// between runs, as planner_wall_ms in summary.json) is printed only with output.frame_wall_time.
//
// Regenerate the goldens after an intended change of the pictures:
//   DMIASIM_UPDATE_GOLDEN=1 ctest --test-dir build/<dir> -R RenderScenarioGolden
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/model.h"
#include "planner/factory.h"
#include "render/image/compare.h"
#include "render/image/png.h"
#include "render/offscreen.h"
#include "render/scene/scene.h"
#include "scenario/loader.h"
#include "sim/outputs.h"
#include "sim/simulation.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = DMIASIM_SOURCE_DIR;
constexpr int kGoldenWidthPx = 640;  // one status line; a 32 x 32 lattice gets 20 px cells

std::vector<std::string> paper_scenarios() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kSource / "scenarios" / "paper")) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::unique_ptr<Model> load_model(const fs::path& file, const Overrides& overrides = {}) {
  return std::make_unique<Model>(compile(load_scenario_file(file.string(), overrides)));
}

/// Counts the run's events and steps (a first pass, no frames).
struct RunShape {
  int events = 0;
  long steps = 0;
};
RunShape run_shape(const Model& model) {
  Simulation sim(model, make_scenario_planner(model));
  sim.run();
  return {static_cast<int>(sim.events().size()), sim.state().step};
}

/// Captures one moment of a run: planning event `event_index`, or else the end of step `step`.
/// The frame is rendered at once, while the snapshot's lattice pointer is valid.
class FrameGrabber final : public SimObserver {
 public:
  FrameGrabber(std::optional<int> event_index, long step, RenderBackend& backend, FrameSize size)
      : event_index_(event_index), step_(step), backend_(backend), size_(size) {}

  void on_event(const Simulation& sim, const PlanEvent& ev) override {
    if (event_index_ && ev.index == *event_index_) grab(sim, sim.snapshot(&ev), ev.trigger);
  }
  void on_step(const Simulation& sim) override {
    if (!event_index_ && sim.state().step == step_) grab(sim, sim.snapshot(), std::nullopt);
  }

  bool grabbed = false;
  std::optional<Trigger> trigger;
  Image image;
  Scene scene;
  Snapshot snap;  // lattice pointer cleared: only the plain data stays valid

 private:
  void grab(const Simulation& sim, Snapshot s, std::optional<Trigger> t) {
    render_frame(sim.model(), s, size_, backend_, image);
    scene = build_scene(sim.model(), s, size_);
    snap = s;
    snap.lattice = nullptr;
    trigger = t;
    grabbed = true;
  }

  std::optional<int> event_index_;
  long step_;
  RenderBackend& backend_;
  FrameSize size_;
};

class RenderScenarioGolden : public ::testing::TestWithParam<std::string> {};

// The second planning event (the first replan: danger area, danger points, old and new path),
// or, for a scenario planned once, the step halfway through the run (robot and trail on the way).
// The exact planner (A*) replaces the scenario's: the goldens pin the drawing, and the clonal
// planners' tuning (which changes their paths) should not invalidate them. Danger signals, the
// danger area and replans come from the simulation and happen with any planner.
TEST_P(RenderScenarioGolden, FrameMatchesGolden) {
  const fs::path file = kSource / "scenarios" / "paper" / (GetParam() + ".yaml");
  const auto model = load_model(file, {{"planner.algorithm", "astar"}});
  const RunShape shape = run_shape(*model);
  ASSERT_GE(shape.events, 1);
  const std::optional<int> event = shape.events >= 2 ? std::optional<int>(1) : std::nullopt;

  OutputSpec out;
  out.frame_width_px = kGoldenWidthPx;
  const FrameSize size = frame_size(*model, out);
  const auto backend = make_osmesa_backend();
  FrameGrabber grab(event, shape.steps / 2, *backend, size);
  Simulation sim(*model, make_scenario_planner(*model));
  sim.add_observer(&grab);
  sim.run();
  sim.remove_observer(&grab);
  ASSERT_TRUE(grab.grabbed);

  // What the frame must show, by layer (the golden pins how it looks).
  const Scene& sc = grab.scene;
  EXPECT_GT(sc.count(Layer::StaticCells), 0);
  EXPECT_EQ(sc.count(Layer::Endpoints), 2);
  EXPECT_EQ(sc.count(Layer::NewPath), 1);
  EXPECT_GE(sc.count(Layer::Robot), 2);  // 3 with the ring of a waiting robot
  EXPECT_GT(sc.count(Layer::Overlay), 0);  // status line and scale bar
  EXPECT_EQ(sc.count(Layer::Grid), 1);     // 20 px cells
  if (event) {
    EXPECT_GT(sc.count(Layer::OldPath), 0);
    if (grab.trigger == Trigger::Danger) {
      EXPECT_GT(sc.count(Layer::DangerPoints), 0);
      EXPECT_GT(sc.count(Layer::DangerArea), 0);
    }
  } else {
    EXPECT_GT(sc.count(Layer::Trail), 0);
  }
  EXPECT_EQ(grab.image.width, size.width_px);
  EXPECT_EQ(grab.image.height, size.height_px);

  const std::string golden = (kSource / "tests" / "render" / "golden" / (GetParam() + ".png")).string();
  const GoldenResult r = compare_with_golden(grab.image, golden, /*tolerance=*/16,
                                             /*max_differing_percent=*/0.5);
  EXPECT_TRUE(r.ok) << GetParam() << " (" << (event ? "event 1" : "step " + std::to_string(shape.steps / 2))
                    << "): " << r.message;
}

INSTANTIATE_TEST_SUITE_P(Paper, RenderScenarioGolden, ::testing::ValuesIn(paper_scenarios()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

/// One run with frames `every` through RunWriter, the way `dmiasim run` wires it, with a fresh
/// renderer (and GL context) per run. Returns the frames folder.
fs::path run_with_frames(const Model& model, const fs::path& out_dir) {
  auto renderer = make_frame_renderer(model, frame_size(model, model.spec.output));
  OutputOptions oo;
  oo.dir = out_dir.string();
  oo.frames = FramesMode::Every;
  oo.frame_writer = [&renderer](const Snapshot& snap, const std::string& path) { renderer->write_png(snap, path); };
  Simulation sim(model, make_scenario_planner(model));
  run_and_write(sim, oo);
  return out_dir / "frames";
}

TEST(RenderScenarioFrames, SameRunTwiceGivesByteIdenticalPngs) {
  const fs::path dir = fs::temp_directory_path() / ("dmiasim_frames_twice_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // The crawler moves at random (seeded) and DMIA-PP is randomised (seeded): 60 steps, ~2 replans.
  const auto model = load_model(kSource / "scenarios" / "paper" / "fig7-crawler.yaml",
                                {{"max_steps", "60"}, {"output.frame_width_px", "400"}});
  const fs::path a = run_with_frames(*model, dir / "a");
  const fs::path b = run_with_frames(*model, dir / "b");

  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(a)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::vector<std::string> names_b;
  for (const auto& e : fs::directory_iterator(b)) names_b.push_back(e.path().filename().string());
  std::sort(names_b.begin(), names_b.end());
  ASSERT_EQ(names, names_b);
  // 61 step frames (0..60) and at least the initial event frame.
  EXPECT_EQ(std::count_if(names.begin(), names.end(), [](const std::string& n) { return n.rfind("step_", 0) == 0; }), 61);
  EXPECT_TRUE(std::binary_search(names.begin(), names.end(), "event_0000_step_00000.png"));
  long different = 0;
  for (const std::string& n : names) {
    const std::string x = slurp(a / n);
    ASSERT_GT(x.size(), 100u) << n;
    if (x != slurp(b / n)) {
      ADD_FAILURE() << n << " differs between the two runs";
      ++different;
    }
  }
  EXPECT_EQ(different, 0);
  // The frames are not all the same picture (the test would pass trivially otherwise).
  EXPECT_NE(slurp(a / "step_00000.png"), slurp(a / "step_00060.png"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dmiasim

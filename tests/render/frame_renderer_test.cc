// The renderer as the simulation uses it: frame_size, make_frame_renderer, write_png.
#include "render/frame_renderer.h"
#include "render/scene/layout.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "render/image/png.h"
#include "render/samples/samples.h"
#include "render/scene/scene.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

class RenderFrameRendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           (std::string("dmiasim_frames_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RenderFrameRendererTest, SameSnapshotTwiceGivesByteIdenticalPng) {
  const samples::SampleFrame f = samples::handmade();
  OutputSpec out;
  out.pixels_per_cell = 20;
  const FrameSize size = frame_size(f.model, out);
  EXPECT_EQ(size.width_px, 320);
  EXPECT_EQ(size.height_px, 240 + text_strip_px(320));
  auto renderer = make_frame_renderer(f.model, size);
  renderer->write_png(f.snap, (dir_ / "a.png").string());
  renderer->write_png(f.snap, (dir_ / "b.png").string());
  auto other = make_frame_renderer(f.model, size);  // a fresh context too
  other->write_png(f.snap, (dir_ / "c.png").string());
  const std::string a = slurp(dir_ / "a.png");
  ASSERT_GT(a.size(), 100u);
  EXPECT_EQ(a, slurp(dir_ / "b.png"));
  EXPECT_EQ(a, slurp(dir_ / "c.png"));
  const Image img = read_png_file((dir_ / "a.png").string());
  EXPECT_EQ(img.width, 320);
  EXPECT_EQ(img.height, 280);
  EXPECT_EQ(img.channels, 3);
  EXPECT_EQ(img.at(7 * 20 + 10, 240 - 2 * 20 - 10), Palette{}.static_cell);  // wall cell (7,2)
  EXPECT_FALSE(fs::exists(dir_ / "a.png.tmp"));
}

TEST_F(RenderFrameRendererTest, DifferentSnapshotsGiveDifferentFrames) {
  samples::SampleFrame f = samples::handmade();
  auto renderer = make_frame_renderer(f.model, {320, 280});
  renderer->write_png(f.snap, (dir_ / "a.png").string());
  f.snap.step = 17;
  renderer->write_png(f.snap, (dir_ / "b.png").string());
  EXPECT_NE(slurp(dir_ / "a.png"), slurp(dir_ / "b.png"));
}

TEST_F(RenderFrameRendererTest, MissingFolderIsARenderErrorAndNoFile) {
  const samples::SampleFrame f = samples::tiny();
  auto renderer = make_frame_renderer(f.model, {100, 88});
  const fs::path path = dir_ / "missing" / "step_00001.png";
  try {
    renderer->write_png(f.snap, path.string());
    FAIL() << "no RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(dir_ / "missing"));
  // The renderer still works afterwards.
  renderer->write_png(f.snap, (dir_ / "ok.png").string());
  EXPECT_TRUE(fs::exists(dir_ / "ok.png"));
}

// The pipeline (PNG encoding on a writer thread) writes the same bytes as the direct renderer,
// every frame in place under its own name once finish() returns.
TEST_F(RenderFrameRendererTest, PipelineWritesTheSameFilesInOrder) {
  samples::SampleFrame f = samples::handmade();
  const FrameSize size{320, 280};
  auto direct = make_frame_renderer(f.model, size);
  auto pipe = make_frame_pipeline(f.model, size, /*queue_depth=*/2);
  for (int k = 0; k < 6; ++k) {
    f.snap.step = k;
    const std::string name = "step_" + std::to_string(k) + ".png";
    direct->write_png(f.snap, (dir_ / ("direct_" + name)).string());
    pipe->submit(f.snap, (dir_ / name).string());
  }
  pipe->finish();
  for (int k = 0; k < 6; ++k) {
    const std::string name = "step_" + std::to_string(k) + ".png";
    EXPECT_EQ(slurp(dir_ / name), slurp(dir_ / ("direct_" + name))) << name;
  }
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().extension(), ".png") << e.path();
}

// A failed write (the folder is missing) stops the pipeline: the next submit or finish throws
// the RenderError naming the file, and no file or temporary file is left behind.
TEST_F(RenderFrameRendererTest, PipelineFailureIsThrownAndLeavesNothing) {
  const samples::SampleFrame f = samples::tiny();
  auto pipe = make_frame_pipeline(f.model, {100, 100 * 3 / 4 + text_strip_px(100)});
  const fs::path bad = dir_ / "missing" / "step_00001.png";
  pipe->submit(f.snap, bad.string());
  bool thrown = false;
  try {
    for (int k = 0; k < 50; ++k) pipe->submit(f.snap, (dir_ / ("late_" + std::to_string(k) + ".png")).string());
    pipe->finish();
  } catch (const RenderError& e) {
    thrown = true;
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(thrown);
  EXPECT_THROW(pipe->finish(), RenderError);  // stays failed
  EXPECT_FALSE(fs::exists(dir_ / "missing"));
  // In order: nothing submitted after the failed frame was written.
  for (const auto& e : fs::directory_iterator(dir_)) ADD_FAILURE() << "left behind: " << e.path();
}

TEST_F(RenderFrameRendererTest, BadSizeIsARenderError) {
  const samples::SampleFrame f = samples::tiny();
  EXPECT_THROW(make_frame_renderer(f.model, {0, 0}), RenderError);
}

}  // namespace
}  // namespace dmiasim

// The dmiasim binary with frames, as a user runs it (a child process, so exit codes and crashes
// are seen as they are): --frame-width / --pixels-per-cell, two runs giving the same pictures,
// and a failing OSMesa (GALLIUM_DRIVER naming no driver makes OSMesa's context creation fail)
// giving a clear error and exit 3 with frames on, and no effect at all with frames none.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "render/image/png.h"
#include "render/scene/layout.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

const std::string kFig7 = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/paper/fig7-crawler.yaml";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct Child {
  bool exited = false;  ///< false: killed by a signal (a crash)
  int code = -1;
  int signal = 0;
  std::string err;
};

class RunFrames : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dmiasim_run_frames_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Runs `env ENV dmiasim run ARGS -q` with `exec`, so a signal in dmiasim is seen as one.
  Child run(const std::vector<std::string>& args, const std::string& env = "") const {
    std::string cmd = "exec env ";  // built by appends: GCC 12's -Wrestrict false positive on "..." + str
    cmd.append(env).append(" ").append(quote(DMIASIM_BIN)).append(" run");
    for (const std::string& a : args) cmd.append(" ").append(quote(a));
    cmd.append(" -q 2>").append(quote((dir_ / "stderr.txt").string())).append(" >/dev/null");
    const int status = std::system(cmd.c_str());
    Child c;
    c.exited = WIFEXITED(status);
    c.code = c.exited ? WEXITSTATUS(status) : -1;
    c.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    c.err = slurp(dir_ / "stderr.txt");
    return c;
  }

  /// Folders under dir_ other than the stderr capture (outputs and temporary outputs).
  std::vector<std::string> folders() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (e.is_directory()) v.push_back(e.path().filename().string());
    }
    return v;
  }

  fs::path dir_;
};

TEST_F(RunFrames, FrameWidthFromTheCommandLine) {
  const Child c = run({kFig7, "--out", (dir_ / "w").string(), "--frames", "events", "--max-steps", "1",
                       "--frame-width", "320"});
  ASSERT_TRUE(c.exited && c.code == 0) << c.code << " " << c.err;
  const Image img = read_png_file((dir_ / "w" / "frames" / "event_0000_step_00000.png").string());
  EXPECT_EQ(img.width, 320);
  EXPECT_EQ(img.height, 320 + text_strip_px(320));  // 32 x 32 cells: square lattice area
}

TEST_F(RunFrames, PixelsPerCellFromTheCommandLineWinsOverWidth) {
  const Child c = run({kFig7, "--out", (dir_ / "p").string(), "--frames", "events", "--max-steps", "1",
                       "--pixels-per-cell", "6", "--frame-width", "1000"});
  ASSERT_TRUE(c.exited && c.code == 0) << c.code << " " << c.err;
  const Image img = read_png_file((dir_ / "p" / "frames" / "event_0000_step_00000.png").string());
  EXPECT_EQ(img.width, 6 * 32);
  EXPECT_EQ(img.height, 6 * 32 + text_strip_px(6 * 32));
}

TEST_F(RunFrames, WidthFlagOverridesTheFilesPixelsPerCell) {
  std::string yaml = slurp(kFig7);
  const std::string key = "output: {frames: events}";
  ASSERT_NE(yaml.find(key), std::string::npos);
  yaml.replace(yaml.find(key), key.size(), "output: {frames: events, pixels_per_cell: 4}");
  const fs::path file = dir_ / "ppc4.yaml";
  std::ofstream(file) << yaml;
  const Child c = run({file.string(), "--out", (dir_ / "o").string(), "--max-steps", "1", "--frame-width", "256"});
  ASSERT_TRUE(c.exited && c.code == 0) << c.code << " " << c.err;
  EXPECT_EQ(read_png_file((dir_ / "o" / "frames" / "event_0000_step_00000.png").string()).width, 256);
  const Child file_only = run({file.string(), "--out", (dir_ / "f").string(), "--max-steps", "1"});
  ASSERT_EQ(file_only.code, 0) << file_only.err;
  EXPECT_EQ(read_png_file((dir_ / "f" / "frames" / "event_0000_step_00000.png").string()).width, 4 * 32);
}

TEST_F(RunFrames, BadFrameSizeIsBadInputAndWritesNothing) {
  const Child narrow = run({kFig7, "--out", (dir_ / "x").string(), "--frame-width", "8"});
  EXPECT_TRUE(narrow.exited);
  EXPECT_EQ(narrow.code, 2) << narrow.err;
  EXPECT_NE(narrow.err.find("output.frame_width_px"), std::string::npos) << narrow.err;
  const Child big = run({kFig7, "--out", (dir_ / "x").string(), "--pixels-per-cell", "300"});
  EXPECT_EQ(big.code, 2) << big.err;
  EXPECT_NE(big.err.find("output.pixels_per_cell"), std::string::npos) << big.err;
  const Child word = run({kFig7, "--out", (dir_ / "x").string(), "--frame-width", "wide"});
  EXPECT_EQ(word.code, 2) << word.err;
  EXPECT_TRUE(folders().empty());
}

// 16384 px wide on a square lattice needs 16384 + strip rows: more than llvmpipe's renderbuffer
// limit. The renderer refuses it with a message; the run exits 3 and leaves no output folder.
TEST_F(RunFrames, FrameBeyondTheGlLimitIsAClearErrorNotACrash) {
  const Child c = run({kFig7, "--out", (dir_ / "big").string(), "--frames", "events", "--frame-width", "16384"});
  ASSERT_TRUE(c.exited) << "killed by signal " << c.signal << ": " << c.err;
  EXPECT_EQ(c.code, 3) << c.err;
  EXPECT_NE(c.err.find("renderer"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("exceeds the GL limit"), std::string::npos) << c.err;
  EXPECT_TRUE(folders().empty());
}

TEST_F(RunFrames, FailingOsmesaIsAClearErrorNotACrash) {
  const Child c = run({kFig7, "--out", (dir_ / "f").string(), "--frames", "events", "--max-steps", "5"},
                      "GALLIUM_DRIVER=no-such-driver");
  ASSERT_TRUE(c.exited) << "killed by signal " << c.signal << ": " << c.err;
  EXPECT_EQ(c.code, 3) << c.err;
  EXPECT_NE(c.err.find("OSMesa: could not create an off-screen OpenGL context"), std::string::npos) << c.err;
  EXPECT_TRUE(folders().empty());
}

// No libOSMesa at all (DMIASIM_OSMESA_LIBRARY points the loader at a file that is not there, as
// on a machine without libosmesa6): frames are refused with a message, a run without frames works.
TEST_F(RunFrames, MissingOsmesaIsAClearErrorAndFramesNoneStillRuns) {
  const std::string env = "DMIASIM_OSMESA_LIBRARY=" + (dir_ / "no" / "libOSMesa.so.8").string();
  const Child c = run({kFig7, "--out", (dir_ / "m").string(), "--frames", "events", "--max-steps", "5"}, env);
  ASSERT_TRUE(c.exited) << "killed by signal " << c.signal << ": " << c.err;
  EXPECT_EQ(c.code, 3) << c.err;
  EXPECT_NE(c.err.find("OSMesa: cannot load libOSMesa"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("install libosmesa6"), std::string::npos) << c.err;
  EXPECT_TRUE(folders().empty());
  const Child none = run({kFig7, "--out", (dir_ / "n").string(), "--frames", "none", "--max-steps", "5"}, env);
  EXPECT_EQ(none.code, 0) << none.err;
  EXPECT_TRUE(fs::exists(dir_ / "n" / "summary.json"));
}

// With frames none the renderer factory is never called: the same broken OSMesa that fails the
// run above (a context creation would fail and exit 3) does not matter at all.
TEST_F(RunFrames, FramesNoneNeverStartsTheRenderer) {
  const Child c = run({kFig7, "--out", (dir_ / "n").string(), "--frames", "none", "--max-steps", "5"},
                      "GALLIUM_DRIVER=no-such-driver");
  ASSERT_TRUE(c.exited) << c.err;
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_TRUE(c.err.empty()) << c.err;
  EXPECT_TRUE(fs::exists(dir_ / "n" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir_ / "n" / "frames"));
  // And the scenario's own default (output.frames: events) is what asks for the renderer.
  const Child d = run({kFig7, "--out", (dir_ / "d").string(), "--max-steps", "5"}, "GALLIUM_DRIVER=no-such-driver");
  EXPECT_EQ(d.code, 3) << d.err;
}

// Two processes, same scenario and seed: the same frame files, and every pixel of the lattice
// area the same. (The text strip shows the planner's wall time, which may differ; the
// simulation-API test in scenario_frames_test.cc compares whole files with it fixed.)
TEST_F(RunFrames, TwoRunsGiveTheSamePictures) {
  for (const char* name : {"a", "b"}) {
    const Child c = run({kFig7, "--out", (dir_ / name).string(), "--frames", "every", "--max-steps", "30",
                         "--frame-width", "256"});
    ASSERT_TRUE(c.exited && c.code == 0) << c.code << " " << c.err;
  }
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_ / "a" / "frames")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::vector<std::string> names_b;
  for (const auto& e : fs::directory_iterator(dir_ / "b" / "frames")) names_b.push_back(e.path().filename().string());
  std::sort(names_b.begin(), names_b.end());
  ASSERT_EQ(names, names_b);
  ASSERT_GE(names.size(), 32u);  // step_00000..step_00030 and the event frames
  const FrameLayout l = make_layout({256, 256 + text_strip_px(256)}, 32, 32, 1.0);
  for (const std::string& n : names) {
    const Image a = read_png_file((dir_ / "a" / "frames" / n).string());
    const Image b = read_png_file((dir_ / "b" / "frames" / n).string());
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    const std::size_t map_bytes = static_cast<std::size_t>(l.map_height_px) * static_cast<std::size_t>(a.width) *
                                  static_cast<std::size_t>(a.channels);
    ASSERT_EQ(a.channels, 3);
    EXPECT_TRUE(std::equal(a.data.begin(), a.data.begin() + static_cast<long>(map_bytes), b.data.begin()))
        << n << ": the lattice area differs";
  }
}

}  // namespace
}  // namespace dmiasim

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

#include "render/frame_renderer.h"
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
  Child run(const std::vector<std::string>& args, const std::string& env = "", bool quiet = true) const {
    std::string cmd = "exec env ";  // built by appends: GCC 12's -Wrestrict false positive on "..." + str
    cmd.append(env).append(" ").append(quote(DMIASIM_BIN)).append(" run");
    for (const std::string& a : args) cmd.append(" ").append(quote(a));
    cmd.append(quiet ? " -q" : "").append(" 2>").append(quote((dir_ / "stderr.txt").string())).append(" >/dev/null");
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

// A valid 10 x 1000 lattice with the default frames (800 px wide) would need
// 80,000 rows, past the GL limit; the frame is made narrower instead (aspect ratio kept) and the
// run succeeds. 16384 px wide on a square lattice likewise fits within 16384 rows.
TEST_F(RunFrames, TallLatticeGetsFramesWithinTheGlLimit) {
  const fs::path file = dir_ / "tall.yaml";
  std::ofstream(file) << "name: tall\nlattice: {width: 10, height: 1000, cell_m: 1.0}\n"
                         "robot: {start: [1, 1], goal: [8, 990], speed_mps: 1.0}\n"
                         "max_steps: 2\noutput: {frames: events}\n";
  const Child c = run({file.string(), "--out", (dir_ / "t").string()});
  ASSERT_TRUE(c.exited) << "killed by signal " << c.signal << ": " << c.err;
  ASSERT_EQ(c.code, 0) << c.err;
  const Image img = read_png_file((dir_ / "t" / "frames" / "event_0000_step_00000.png").string());
  EXPECT_LE(img.height, kMaxFrameSidePx);
  EXPECT_EQ(img.height - text_strip_px(img.width), 100 * img.width);  // 10 : 1000 kept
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

// Two processes, same scenario and seed: byte-identical frame files (deterministic by default;
// the planner's wall time is printed only with output.frame_wall_time, which is then the one
// difference).
TEST_F(RunFrames, TwoRunsGiveByteIdenticalFrames) {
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
  for (const std::string& n : names) {
    ASSERT_EQ(n.find(".tmp"), std::string::npos) << n;  // every frame renamed into place
    const std::string a = slurp(dir_ / "a" / "frames" / n);
    ASSERT_GT(a.size(), 100u) << n;
    EXPECT_TRUE(a == slurp(dir_ / "b" / "frames" / n)) << n << " differs between the two runs";
  }
  EXPECT_NE(slurp(dir_ / "a" / "frames" / "step_00000.png"), slurp(dir_ / "a" / "frames" / "step_00030.png"));

  // With output.frame_wall_time the strip prints the replanning time: the lattice area is the same.
  const Child w = run({kFig7, "--out", (dir_ / "w").string(), "--frames", "events", "--max-steps", "30",
                       "--frame-width", "256", "--set", "output.frame_wall_time=true"});
  ASSERT_EQ(w.code, 0) << w.err;
  const std::string first = "event_0000_step_00000.png";
  const Image plain = read_png_file((dir_ / "a" / "frames" / first).string());
  const Image timed = read_png_file((dir_ / "w" / "frames" / first).string());
  ASSERT_EQ(plain.width, timed.width);
  const std::size_t map_bytes = 256u * 256u * 3u;  // 32 x 32 cells: the top 256 rows
  EXPECT_TRUE(std::equal(plain.data.begin(), plain.data.begin() + static_cast<long>(map_bytes), timed.data.begin()));
  EXPECT_FALSE(plain.data == timed.data);  // "replan ... ms" in the strip
}

// Step frames carry the latest event's danger area until the next event: every step frame after
// a danger signal shows red danger-area pixels, so a video shows each signal.
TEST_F(RunFrames, StepFramesShowTheLatestDangerSignal) {
  // Seed 6: danger signals at steps 84 and 91.
  const Child c = run({kFig7, "--out", (dir_ / "d").string(), "--frames", "every", "--max-steps", "90",
                       "--seed", "6", "--frame-width", "256"});
  ASSERT_EQ(c.code, 0) << c.err;
  std::vector<std::string> events;
  for (const auto& e : fs::directory_iterator(dir_ / "d" / "frames")) {
    const std::string n = e.path().filename().string();
    if (n.rfind("event_", 0) == 0 && n != "event_0000_step_00000.png") events.push_back(n);
  }
  std::sort(events.begin(), events.end());
  ASSERT_FALSE(events.empty()) << "fig7 seed 6 raises a danger signal within 90 steps";
  const long step = std::stol(events[0].substr(events[0].find("_step_") + 6, 5));
  const auto reddish = [](const Image& img) {
    long n = 0;
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < img.width; ++x) {
        const Rgba p = img.at(x, y);
        n += p.r > p.g + 25 && p.r > p.b + 25 && p.g > 150 ? 1 : 0;  // translucent red over paper
      }
    return n;
  };
  char name[32];
  std::snprintf(name, sizeof name, "step_%05ld.png", std::min(step + 5, 90L));
  const Image later = read_png_file((dir_ / "d" / "frames" / name).string());
  EXPECT_GT(reddish(later), 20) << name << ": no danger area after the signal at step " << step;
}

// Without the font file the frames still come, with the bitmap font, and stderr says so once.
TEST_F(RunFrames, MissingFontFallsBackToTheBitmapFontAndSaysSoOnce) {
  const Child c = run({kFig7, "--out", (dir_ / "f").string(), "--frames", "every", "--max-steps", "5",
                       "--frame-width", "256"}, "DMIASIM_FONT=" + (dir_ / "no-font.ttf").string());
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.err.find("using the built-in bitmap font"), std::string::npos) << c.err;
  EXPECT_EQ(c.err.find("bitmap font"), c.err.rfind("bitmap font")) << "said more than once: " << c.err;
  EXPECT_TRUE(fs::exists(dir_ / "f" / "frames" / "step_00005.png"));
}

// `run` prints progress only on a terminal: with stderr a file there is no carriage return, and
// with frames none nothing at all.
TEST_F(RunFrames, NoProgressWhenStderrIsNotATerminal) {
  const Child c = run({kFig7, "--out", (dir_ / "p").string(), "--frames", "every", "--max-steps", "20",
                       "--frame-width", "64"}, "", /*quiet=*/false);
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(c.err.find('\r'), std::string::npos) << c.err;
  EXPECT_EQ(c.err.find("dmiasim run: step"), std::string::npos) << c.err;
}

}  // namespace
}  // namespace dmiasim

// Output failures of `dmiasim run` (the real binary, forked): an output folder that cannot be
// made, a "full disk" (RLIMIT_FSIZE in the child, SIGXFSZ ignored, so writes fail with EFBIG) on
// each output file in turn, and a frame that cannot be written. Each gives a clear message, exit
// 3, and leaves neither the final folder nor the temporary one behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;

constexpr int kExitIo = 3;  // core/error.h kExitInternal: an I/O or internal failure

// A short run with movers crossing the path: several events, a few dozen trajectory rows.
std::string scenario_path() { return std::string(DMIASIM_SOURCE_DIR) + "/scenarios/examples/movers-replan.yaml"; }

class OutputErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dmiasim_output_errors_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "scratch");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Nothing but the scratch folder (and what the test made itself) is in dir_.
  void expect_no_output(const std::vector<std::string>& allowed = {}) const {
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      if (name == "scratch") continue;
      bool ok = false;
      for (const std::string& a : allowed) ok = ok || name == a;
      EXPECT_TRUE(ok) << "left behind: " << e.path();
    }
  }

  // Sizes of the files a complete run writes, by path relative to the output folder.
  std::map<std::string, std::uintmax_t> full_run_sizes(const std::vector<std::string>& extra_args) {
    const fs::path out = dir_ / "full";
    std::vector<std::string> args{"run", scenario_path(), "--out", out.string(), "-q"};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    const sp::Result r = sp::run(args, dir_ / "scratch");
    EXPECT_EQ(r.code, 0) << r.err;
    std::map<std::string, std::uintmax_t> sizes;
    for (const auto& e : fs::recursive_directory_iterator(out)) {
      if (e.is_regular_file()) sizes[fs::relative(e.path(), out).string()] = e.file_size();
    }
    fs::remove_all(out);
    return sizes;
  }

  sp::Result run_limited(const std::vector<std::string>& extra_args, long long limit) {
    std::vector<std::string> args{"run", scenario_path(), "--out", (dir_ / "out").string(), "-q"};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    return sp::run(args, dir_ / "scratch", "", limit);
  }

  fs::path dir_;
};

TEST_F(OutputErrors, OutputFolderUnderAFileIsAnIoError) {
  std::ofstream(dir_ / "plain-file") << "not a folder\n";
  const sp::Result r = sp::run({"run", scenario_path(), "--out", (dir_ / "plain-file" / "out").string(), "--frames", "none"},
                               dir_ / "scratch");
  EXPECT_EQ(r.code, kExitIo);
  EXPECT_NE(r.err.find("dmiasim run: cannot create "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("plain-file/out.tmp-"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  expect_no_output({"plain-file"});
}

TEST_F(OutputErrors, ReadOnlyFileSystemIsAnIoError) {
  // /proc/self is not writable even for root.
  const sp::Result r = sp::run({"run", scenario_path(), "--out", "/proc/self/dmiasim-out", "--frames", "none"},
                               dir_ / "scratch");
  EXPECT_EQ(r.code, kExitIo);
  EXPECT_NE(r.err.find("dmiasim run: cannot create /proc/self/dmiasim-out.tmp-"), std::string::npos) << r.err;
}

// The wall-time numbers in summary.json and events.jsonl vary in length from run to run: a limit
// is this far below a file's measured size, and this far above the others'.
std::uintmax_t slack(std::uintmax_t size) { return std::max<std::uintmax_t>(256, size / 10); }

// For each of the three files every run writes: a file-size limit below its full size (and
// above the other two) makes exactly that file fail.
TEST_F(OutputErrors, FullDiskOnEachFileIsAnIoErrorAndLeavesNothing) {
  const auto sizes = full_run_sizes({"--frames", "none"});
  ASSERT_EQ(sizes.size(), 3u);
  int tried = 0;
  for (const auto& [name, size] : sizes) {
    std::uintmax_t others = 0;
    for (const auto& [n2, s2] : sizes) {
      if (n2 != name) others = std::max(others, s2);
    }
    if (size <= others + slack(size) + slack(others)) continue;  // cannot fail it alone
    ++tried;
    const sp::Result r = run_limited({"--frames", "none"}, static_cast<long long>(size - slack(size)));
    EXPECT_EQ(r.code, kExitIo) << name << ": " << r.err;
    EXPECT_NE(r.err.find("dmiasim run: cannot write"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << "the message should name " << name << ": " << r.err;
    expect_no_output();
  }
  EXPECT_GE(tried, 1);
  // A limit far below everything: the header line of trajectory.csv still fits, the first event
  // line does not.
  const sp::Result r = run_limited({"--frames", "none"}, 64);
  EXPECT_EQ(r.code, kExitIo) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  expect_no_output();
}

TEST_F(OutputErrors, FailedFrameWriteIsAnIoErrorAndLeavesNothing) {
  const sp::Result probe = sp::run({"run", scenario_path(), "--out", (dir_ / "probe").string(), "-q", "--frames", "events"},
                                   dir_ / "scratch");
  if (probe.code == 2 && probe.err.find("renderer") != std::string::npos) GTEST_SKIP() << "built without the renderer";
  fs::remove_all(dir_ / "probe");
  const auto sizes = full_run_sizes({"--frames", "events"});
  std::uintmax_t smallest_png = UINTMAX_MAX, largest_other = 0;
  for (const auto& [name, size] : sizes) {
    if (name.rfind("frames/", 0) == 0) {
      smallest_png = std::min(smallest_png, size);
    } else {
      largest_other = std::max(largest_other, size);
    }
  }
  ASSERT_NE(smallest_png, UINTMAX_MAX) << "no frames were written";
  if (smallest_png <= largest_other + slack(largest_other) + 1) {
    GTEST_SKIP() << "frames (" << smallest_png << " bytes) are not larger than the other files (" << largest_other << ")";
  }
  const sp::Result r = run_limited({"--frames", "events"}, static_cast<long long>(smallest_png - 1));
  EXPECT_EQ(r.code, kExitIo) << r.err;
  EXPECT_NE(r.err.find("dmiasim run: renderer: cannot write frame "), std::string::npos) << r.err;
  expect_no_output();
}

// A forced run whose output fails early (the first event line does not fit): the old run stays.
TEST_F(OutputErrors, ExistingOutputSurvivesAForcedRunThatFailsEarly) {
  fs::create_directories(dir_ / "out");
  std::ofstream(dir_ / "out" / "keep.txt") << "an earlier run\n";
  std::ofstream(dir_ / "out" / "summary.json") << "{}\n";  // the marker of an earlier output
  const sp::Result r = run_limited({"--frames", "none", "--force"}, 64);
  EXPECT_EQ(r.code, kExitIo) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "keep.txt"));
  expect_no_output({"out"});
}

// Sets an environment variable for the children started in one test.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
};

// A forced run that gets all the way to the last step, moving its folder into place, and fails
// there (the seam DMIASIM_TEST_FAIL_FINAL_RENAME in RunWriter::finish): the old run was moved
// aside and is put back, whole, under its name; neither the new run nor the moved copy is left.
TEST_F(OutputErrors, ExistingOutputSurvivesAFailedForcedRun) {
  fs::create_directories(dir_ / "out" / "sub");
  std::ofstream(dir_ / "out" / "keep.txt") << "an earlier run\n";
  std::ofstream(dir_ / "out" / "summary.json") << "{}\n";  // the marker of an earlier output
  std::ofstream(dir_ / "out" / "sub" / "also.txt") << "nested\n";
  sp::Result r;
  {
    const ScopedEnv fail("DMIASIM_TEST_FAIL_FINAL_RENAME", "1");
    r = run_limited({"--frames", "none", "--force"}, -1);
  }
  EXPECT_EQ(r.code, kExitIo) << r.err;
  EXPECT_NE(r.err.find("dmiasim run: cannot rename "), std::string::npos) << r.err;
  EXPECT_EQ(sp::read_all((dir_ / "out" / "keep.txt").string()), "an earlier run\n");
  EXPECT_EQ(sp::read_all((dir_ / "out" / "sub" / "also.txt").string()), "nested\n");
  EXPECT_EQ(sp::read_all((dir_ / "out" / "summary.json").string()), "{}\n");  // the old one, not the new
  expect_no_output({"out"});  // no out.tmp-PID, no out.old-PID
}

// The same without the seam: the new run replaces the old one, and the moved-aside copy is gone.
TEST_F(OutputErrors, ForcedRunReplacesTheOldRunAndLeavesNoCopy) {
  fs::create_directories(dir_ / "out");
  std::ofstream(dir_ / "out" / "keep.txt") << "an earlier run\n";
  std::ofstream(dir_ / "out" / "summary.json") << "{}\n";  // the marker of an earlier output
  const sp::Result r = run_limited({"--frames", "none", "--force"}, -1);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "keep.txt"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "summary.json"));
  expect_no_output({"out"});
}

}  // namespace
}  // namespace dmiasim

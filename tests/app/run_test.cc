// `dmiasim run` end to end through run_scenario(): exit codes, what is (not) written, --check.
#include "app/run_command.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;

std::string example(const std::string& name) {
  return std::string(DMIASIM_SOURCE_DIR) + "/scenarios/examples/" + name;
}

class RunCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dmiasim_run_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunOptions options(const std::string& scenario) const {
    RunOptions o;
    o.scenario = scenario;
    o.out_dir = (dir_ / "out").string();
    o.frames = "none";
    o.quiet = true;
    return o;
  }
  bool nothing_written() const { return fs::is_empty(dir_); }

  fs::path dir_;
};

std::string write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

TEST_F(RunCommand, StaticMapRunsAndPassesItsExpectations) {
  RunOptions o = options(example("static-map.yaml"));
  o.check = true;
  ::testing::internal::CaptureStdout();
  const int code = run_scenario(o);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(code, kExitOk);
  EXPECT_NE(out.find("check: 5 expectations passed"), std::string::npos) << out;
  for (const char* f : {"summary.json", "events.jsonl", "trajectory.csv"}) EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  std::ifstream in(dir_ / "out" / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["outcome"], "reached");
  EXPECT_EQ(s["planner"], "astar");
}

TEST_F(RunCommand, FailedExpectationExitsOneAndSaysWhich) {
  RunOptions o = options(example("static-map.yaml"));
  o.check = true;
  o.sets = {"expect.steps_max=3"};
  ::testing::internal::CaptureStdout();
  const int code = run_scenario(o);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(code, kExitCheckFailed);
  EXPECT_NE(out.find("expect.steps_max: expected <= 3, got "), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "summary.json"));  // the run itself is kept
}

TEST_F(RunCommand, MissingScenarioIsBadInputAndWritesNothing) {
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_scenario(options((dir_ / "nope.yaml").string())), kExitBadInput);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("nope.yaml"), std::string::npos) << err;
  EXPECT_TRUE(nothing_written());
}

TEST_F(RunCommand, BadYamlIsBadInputAndWritesNothing) {
  const fs::path scen_dir = fs::temp_directory_path() / ("dmiasim_run_test_src_" + std::to_string(::getpid()));
  fs::create_directories(scen_dir);
  const std::string bad = write_file(scen_dir / "bad.yaml", "name: bad\nlattice: {width: 8, height: 8}\nrobot: {start: [1, 1], goal: [99, 1]}\n");
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_scenario(options(bad)), kExitBadInput);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("robot.goal"), std::string::npos) << err;
  EXPECT_TRUE(nothing_written());
  fs::remove_all(scen_dir);
}

TEST_F(RunCommand, OverridesAreValidatedLikeTheFile) {
  RunOptions o = options(example("static-map.yaml"));
  o.planner = "no-such-planner";
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_scenario(o), kExitBadInput);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("planner.algorithm"), std::string::npos);
  o.planner.clear();
  o.max_steps = -5;
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_scenario(o), kExitBadInput);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("max_steps"), std::string::npos);
  o.max_steps.reset();
  o.sets = {"no-equals-sign"};
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_scenario(o), kExitBadInput);
  ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(nothing_written());
}

TEST_F(RunCommand, SeedAndMaxStepsOverridesReachTheSummary) {
  RunOptions o = options(example("static-map.yaml"));
  o.seed = 99;
  o.max_steps = 5;
  EXPECT_EQ(run_scenario(o), kExitOk);
  std::ifstream in(dir_ / "out" / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["seed"], 99);
  EXPECT_EQ(s["steps"], 5);
  EXPECT_EQ(s["outcome"], "timeout");
}

TEST_F(RunCommand, AWalledInGoalEndsAtStepZeroAndSaysWhy) {
  RunOptions o = options(example("enclosed-goal.yaml"));
  o.quiet = false;
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run_scenario(o), kExitOk);
  ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("no_path: the goal (8, 4) can never be reached from the start (1, 1)"), std::string::npos) << err;
  std::ifstream in(dir_ / "out" / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["steps"], 0);
  EXPECT_EQ(s["outcome"], "no_path");
  EXPECT_EQ(s["events"], 0);
  EXPECT_NE(s["outcome_reason"].get<std::string>().find("the start's region has 71 cells, the goal's 9"), std::string::npos);
}

TEST_F(RunCommand, ExistingOutputIsRefusedUnlessForced) {
  fs::create_directories(dir_ / "out");
  write_file(dir_ / "out" / "mine.txt", "keep me");
  write_file(dir_ / "out" / "summary.json", "{}");  // an earlier run: --force replaces only those
  RunOptions o = options(example("static-map.yaml"));
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_scenario(o), kExitBadInput);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("--force"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "mine.txt"));
  o.force = true;
  EXPECT_EQ(run_scenario(o), kExitOk);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "mine.txt"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "summary.json"));
  // No temporary folder is left behind.
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().filename(), "out");
}

TEST_F(RunCommand, DefaultOutputFolderIsOutSlashName) {
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  RunOptions o = options(example("enclosed-goal.yaml"));
  o.out_dir.clear();
  const int code = run_scenario(o);
  fs::current_path(cwd);
  EXPECT_EQ(code, kExitOk);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "enclosed-goal" / "summary.json"));
}

TEST_F(RunCommand, LatticeDumpsOnePgmPerEvent) {
  RunOptions o = options(example("movers-replan.yaml"));
  o.dump_lattice = true;
  EXPECT_EQ(run_scenario(o), kExitOk);
  std::ifstream in(dir_ / "out" / "events.jsonl");
  std::string line;
  long events = 0;
  while (std::getline(in, line)) {
    const nlohmann::json ev = nlohmann::json::parse(line);
    EXPECT_TRUE(fs::exists(dir_ / "out" / ev["lattice"].get<std::string>())) << line;
    ++events;
  }
  EXPECT_GE(events, 2);
  long files = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "out" / "lattice")) files += e.path().extension() == ".pgm";
  EXPECT_EQ(files, events);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "lattice" / "event_0000_step_00000.pgm"));
}

TEST_F(RunCommand, FramesNeedTheRenderer) {
  RunOptions o = options(example("static-map.yaml"));
  o.max_steps = 2;
  o.frames = "events";
#ifdef DMIASIM_HAVE_RENDER
  EXPECT_EQ(run_scenario(o), kExitOk);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "frames" / "event_0000_step_00000.png"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "frames" / "step_00000.png"));
#else
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_scenario(o), kExitBadInput);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("renderer"), std::string::npos);
  EXPECT_TRUE(nothing_written());
#endif
}

}  // namespace
}  // namespace dmiasim

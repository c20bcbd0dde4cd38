// `dmiasim compare` under damage, through the real binary: a destination that cannot be created
// fails before the first run, and SIGINT/SIGTERM write the finished runs marked partial.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../app/subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;
using nlohmann::json;

const std::string kFig7 = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/paper/fig7-crawler.yaml";

class CompareDamage : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("compare_damage_test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// A regular file where a parent folder should be: nothing can be created there. The command says
// so and exits 3 (an I/O error) before any run: no progress line, no folder, no temporary left.
TEST_F(CompareDamage, AnOutThatCannotBeCreatedFailsBeforeTheFirstRun) {
  std::ofstream(dir_ / "blocker") << "a file\n";
  const fs::path out = dir_ / "blocker" / "sub" / "out";
  const sp::Result r = sp::run({"compare", kFig7, "--planners", "dmia,astar", "--seeds", "1-3", "--out", out.string()},
                               dir_);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("cannot create the folder"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing was run"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("run 1/"), std::string::npos) << "a run started: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"blocker"}));
}

// An existing file as --out is refused as bad input (exit 2), also before any run.
TEST_F(CompareDamage, AFileAsOutIsBadInput) {
  std::ofstream(dir_ / "taken") << "x\n";
  const sp::Result r = sp::run({"compare", kFig7, "--planners", "astar", "--seeds", "1", "--out",
                                (dir_ / "taken").string()},
                               dir_);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.find("run 1/"), std::string::npos) << r.err;
}

int wait_exit_within(pid_t pid, double limit_s) {
  int code = -1;
  const bool exited = sp::wait_until(
      [&] {
        int status = 0;
        if (::waitpid(pid, &status, WNOHANG) != pid) return false;
        code = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 1000 + WTERMSIG(status) : -1;
        return true;
      },
      limit_s);
  if (exited) return code;
  ::kill(pid, SIGKILL);
  sp::wait_exit(pid);
  return -2;
}

class CompareInterrupt : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("compare_interrupt_test-" + std::to_string(::getpid()) + "-" + std::to_string(GetParam()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// 40 seeds x 2 planners; the signal comes after the second finished run. The command stops at
// the next step, writes the finished runs as compare.json with "partial": true (and the tables),
// says so on stderr and exits 128 + the signal.
TEST_P(CompareInterrupt, WritesTheFinishedRunsMarkedPartial) {
  const int sig = GetParam();
  const fs::path out = dir_ / "out";
  sp::ChildOptions child;
  child.stdout_file = (dir_ / "stdout.txt").string();
  child.stderr_file = (dir_ / "stderr.txt").string();
  const pid_t pid = sp::spawn({"compare", kFig7, "--planners", "dmia,ais", "--seeds", "1-40", "--equal-evaluations",
                               "--out", out.string()},
                              child);
  ASSERT_GT(pid, 0);
  const bool started = sp::wait_until(
      [&] { return sp::read_all(child.stderr_file).find("run 2/80") != std::string::npos; }, 120.0);
  ASSERT_EQ(::kill(pid, started ? sig : SIGKILL), 0);
  const int rc = wait_exit_within(pid, 60.0);
  const std::string err = sp::read_all(child.stderr_file), stdout_text = sp::read_all(child.stdout_file);
  ASSERT_TRUE(started) << err;
  ASSERT_EQ(rc, 128 + sig) << err;
  EXPECT_NE(err.find(sig == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM"), std::string::npos) << err;
  EXPECT_NE(err.find("marked partial"), std::string::npos) << err;
  std::ifstream f(out / "compare.json");
  ASSERT_TRUE(f.good()) << "nothing written: " << err;
  const json j = json::parse(f);
  EXPECT_TRUE(j["partial"].get<bool>());
  EXPECT_EQ(j["planned_runs"].get<long>(), 80);
  const long finished = j["finished_runs"].get<long>();
  EXPECT_GE(finished, 2);
  EXPECT_LT(finished, 80);
  EXPECT_EQ(static_cast<long>(j["runs"].size()), finished);
  long counted = 0;
  for (const json& run : j["runs"]) EXPECT_NE(run["outcome"], "interrupted") << "a cut-short run was kept";
  for (const auto& [name, row] : j["rows"].items()) counted += row["runs"].get<long>();
  EXPECT_EQ(counted, finished);
  for (const char* name : {"compare.csv", "compare-phases.csv", "compare-pairs.csv", "compare.md"}) {
    EXPECT_TRUE(fs::exists(out / name)) << name;
  }
  EXPECT_NE(sp::read_all((out / "compare.md").string()).find("PARTIAL"), std::string::npos);
  EXPECT_NE(stdout_text.find("PARTIAL: interrupted"), std::string::npos) << stdout_text;
  // No temporary folder is left beside the output.
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

INSTANTIATE_TEST_SUITE_P(Signals, CompareInterrupt, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& p) { return p.param == SIGINT ? "SIGINT" : "SIGTERM"; });

}  // namespace
}  // namespace dmiasim

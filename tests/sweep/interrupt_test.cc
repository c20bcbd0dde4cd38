// SIGINT and SIGTERM sent to a running `dmiasim sweep` process (fork + exec of the real binary):
// it stops starting runs, writes no cut-short run, exits 130 / 143; the same command resumes it
// and the folder then holds every run exactly once, the lines from before the signal unchanged.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <csignal>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../app/subprocess.h"
#include "study/compare_report.h"
#include "sweep/grid.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;
using nlohmann::json;

std::size_t line_count(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n' ? 1 : 0;
  return n;
}

// Waits for the child at most `limit_s` seconds; a child still running then is killed and -2 is
// returned. A safety net against a program that ignores the signal, not a timing assertion: a
// signalled run ends after the step it is in.
int wait_exit_within(pid_t pid, double limit_s) {
  int code = -1;
  const bool exited = sp::wait_until(
      [&] {
        int status = 0;
        const pid_t r = ::waitpid(pid, &status, WNOHANG);
        if (r != pid) return false;
        code = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 1000 + WTERMSIG(status) : -1;
        return true;
      },
      limit_s);
  if (exited) return code;
  ::kill(pid, SIGKILL);
  sp::wait_exit(pid);
  return -2;
}

class SweepInterrupt : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sweep_interrupt_test-" + std::to_string(::getpid()) + "-" +
                                        std::to_string(GetParam()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_P(SweepInterrupt, StopsFlushesExitsWithTheSignalAndResumes) {
  const int sig = GetParam();
  const std::string scenario = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/paper/fig7-crawler.yaml";
  const std::string sets = "planner.algorithm=dmia,ais", seeds = "1-30";
  const fs::path out = dir_ / "out", results = out / "results.jsonl";
  const std::vector<std::string> args = {"sweep", scenario, "--set", sets, "--seeds", seeds,
                                         "--jobs", "2", "--out", out.string()};
  sp::ChildOptions child;
  child.stdout_file = (dir_ / "stdout.txt").string();
  child.stderr_file = (dir_ / "stderr.txt").string();
  const auto log = [&] { return sp::read_all(child.stdout_file) + sp::read_all(child.stderr_file); };

  const pid_t pid = sp::spawn(args, child);
  ASSERT_GT(pid, 0);
  // Wait (bounded) until the sweep has written two results, then signal it.
  const bool started = sp::wait_until([&] { return line_count(sp::read_all(results.string())) >= 2; }, 120.0);
  ASSERT_EQ(::kill(pid, started ? sig : SIGKILL), 0);
  const int rc = wait_exit_within(pid, 60.0);
  const std::string log_text = log();
  ASSERT_TRUE(started) << "the sweep never wrote two results: " << log_text;
  // 58 runs were still to do when the signal was sent: a sweep that exits 0 ignored it.
  ASSERT_NE(rc, 0) << "the sweep ran to the end after the signal: " << log_text;
  ASSERT_EQ(rc, 128 + sig) << log_text;
  EXPECT_NE(log_text.find(sig == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM"), std::string::npos)
      << log_text;
  // No run starts after the signal: only the ones running then (at most --jobs 2) are cut short.
  const std::size_t at = log_text.find(" stopped mid-run");
  ASSERT_NE(at, std::string::npos) << log_text;
  const std::size_t open = log_text.rfind('(', at);
  ASSERT_NE(open, std::string::npos) << log_text;
  const int cut_short = std::stoi(log_text.substr(open + 1, at - open - 1));
  EXPECT_LE(cut_short, 2) << "runs were started after the signal: " << log_text;

  const std::string before = sp::read_all(results.string());
  ASSERT_FALSE(before.empty());
  EXPECT_EQ(before.back(), '\n');  // flushed: no torn line
  const std::size_t n_before = line_count(before);
  EXPECT_GE(n_before, 2u);
  EXPECT_LT(n_before, 60u);
  for (std::istringstream in(before); !in.eof();) {
    std::string l;
    if (!std::getline(in, l) || l.empty()) continue;
    EXPECT_NE(json::parse(l)["summary"]["outcome"], "interrupted") << l;
  }

  // The same command again finishes the sweep.
  ASSERT_EQ(sp::wait_exit(sp::spawn(args, child)), 0) << log();
  const std::string after = sp::read_all(results.string());
  EXPECT_EQ(after.substr(0, before.size()), before);  // nothing lost

  const std::vector<SweepRun> expected = expand({parse_axis(sets)}, parse_seeds(seeds));
  std::set<std::string> want, got;
  for (const SweepRun& r : expected) want.insert(r.id);
  std::size_t lines = 0;
  for (std::istringstream in(after); !in.eof();) {
    std::string l;
    if (!std::getline(in, l) || l.empty()) continue;
    ++lines;
    const json j = json::parse(l);
    EXPECT_NE(j["summary"]["outcome"], "interrupted");
    got.insert(j["run_id"].get<std::string>());
  }
  EXPECT_EQ(lines, expected.size());  // nothing repeated
  EXPECT_EQ(got, want);               // nothing missing
}

INSTANTIATE_TEST_SUITE_P(Signals, SweepInterrupt, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& p) { return p.param == SIGINT ? "SIGINT" : "SIGTERM"; });

}  // namespace
}  // namespace dmiasim

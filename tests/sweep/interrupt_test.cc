// SIGINT and SIGTERM sent to a running `dmiasim sweep` process (fork + exec of the real binary):
// it stops starting runs, writes no cut-short run, exits 130 / 143; the same command resumes it
// and the folder then holds every run exactly once, the lines from before the signal unchanged.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/compare.h"
#include "sweep/grid.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

std::size_t line_count(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n' ? 1 : 0;
  return n;
}

// Starts DMIASIM_BIN with `args`, stdout and stderr into `log`.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  std::string bin = DMIASIM_BIN;
  argv.push_back(bin.data());
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// The exit status, or 1000 + signal when the process was killed by one.
int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 1000 + WTERMSIG(status);
  return -1;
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
  const fs::path out = dir_ / "out", results = out / "results.jsonl", log = dir_ / "log.txt";
  const std::vector<std::string> args = {"sweep", scenario, "--set", sets, "--seeds", seeds,
                                         "--jobs", "2", "--out", out.string()};

  const pid_t pid = spawn(args, log);
  ASSERT_GT(pid, 0);
  // Wait (bounded) until the sweep has written two results, then signal it.
  for (int i = 0; i < 120000 && line_count(read_file(results)) < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(::kill(pid, sig), 0);
  const int rc = wait_for(pid);
  const std::string log_text = read_file(log);
  if (rc == 0) GTEST_SKIP() << "the sweep finished before the signal arrived";
  ASSERT_EQ(rc, 128 + sig) << log_text;
  EXPECT_NE(log_text.find(sig == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM"), std::string::npos)
      << log_text;

  const std::string before = read_file(results);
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
  const pid_t again = spawn(args, log);
  ASSERT_EQ(wait_for(again), 0) << read_file(log);
  const std::string after = read_file(results);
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

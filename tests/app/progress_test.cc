// Progress on stderr through the real binary: `compare` prints one line per run when stderr is
// not a terminal (a log gets whole lines, no carriage returns); `run` with frames redraws one
// line in place when stderr is a terminal (a pseudo-terminal here) and ends it with a newline.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "subprocess.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;
namespace sp = testing_subprocess;

const std::string kStaticMap = std::string(DMIASIM_SOURCE_DIR) + "/scenarios/examples/static-map.yaml";

class Progress : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dmiasim_progress_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Progress, CompareIntoALogPrintsOneLinePerRun) {
  const sp::Result r = sp::run({"compare", kStaticMap, "--planners", "astar,dstar-lite", "--seeds", "1-3", "--out",
                                (dir_ / "c").string()},
                               dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  std::string expected;
  for (int k = 1; k <= 6; ++k) expected += "dmiasim compare: run " + std::to_string(k) + "/6\n";
  EXPECT_EQ(r.err, expected);
}

/// Runs the binary with stderr on a pseudo-terminal; returns what the terminal received.
std::string run_on_a_terminal(const std::vector<std::string>& args, const fs::path& dir, int* code) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) return "no pty";
  const std::string slave_name = ::ptsname(master);
  std::vector<std::string> all{DMIASIM_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out_file = (dir / "stdout.txt").string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int slave = ::open(slave_name.c_str(), O_RDWR | O_NOCTTY);
    const int out = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (slave < 0 || out < 0 || ::dup2(slave, 2) < 0 || ::dup2(out, 1) < 0) ::_exit(126);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  std::string got;
  char buf[4096];
  int status = 0;
  for (;;) {
    pollfd p{master, POLLIN, 0};
    if (::poll(&p, 1, 50) > 0) {
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n > 0) got.append(buf, static_cast<std::size_t>(n));
    }
    if (::waitpid(pid, &status, WNOHANG) == pid) break;
  }
  for (;;) {  // what is left after the child ended
    pollfd p{master, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) break;
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n <= 0) break;
    got.append(buf, static_cast<std::size_t>(n));
  }
  ::close(master);
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : 1000;
  return got;
}

TEST_F(Progress, RunWithFramesOnATerminalRedrawsOneLine) {
  int code = -1;
  const std::string tty = run_on_a_terminal({"run", kStaticMap, "--frames", "every", "--frame-width", "64", "--out",
                                             (dir_ / "r").string()},
                                            dir_, &code);
  ASSERT_EQ(code, 0) << tty;
  EXPECT_NE(tty.find("\rdmiasim run: step 0 of at most 200, 1 frame"), std::string::npos) << tty;
  EXPECT_EQ(tty.back(), '\n') << tty;  // ended before the summary line (on stdout)
  // The same run into a log: nothing on stderr.
  const sp::Result log = sp::run({"run", kStaticMap, "--frames", "every", "--frame-width", "64", "--out",
                                  (dir_ / "l").string()},
                                 dir_);
  ASSERT_EQ(log.code, 0) << log.err;
  EXPECT_EQ(log.err, "");
}

}  // namespace
}  // namespace dmiasim

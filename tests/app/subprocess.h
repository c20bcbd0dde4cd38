// Runs the real dmiasim binary (DMIASIM_BINARY) in a child process for the end-to-end tests:
// its exit status, stdout and stderr, optionally under a file-size limit or with a signal sent
// once a condition holds.
#pragma once

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace dmiasim::testing_subprocess {

struct ChildOptions {
  std::string cwd;                 ///< working folder of the child (empty: inherit)
  std::string stdout_file;         ///< where the child's stdout goes (required)
  std::string stderr_file;         ///< where the child's stderr goes (required)
  long long file_size_limit = -1;  ///< RLIMIT_FSIZE in bytes for the child (-1: unchanged)
};

inline std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Forks and execs DMIASIM_BINARY with `args` (without argv[0]). Returns the child's pid.
inline pid_t spawn(const std::vector<std::string>& args, const ChildOptions& o) {
  std::vector<std::string> all{DMIASIM_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  // Child: only async-signal-safe calls from here to exec.
  if (!o.cwd.empty() && ::chdir(o.cwd.c_str()) != 0) ::_exit(126);
  const int out = ::open(o.stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err = ::open(o.stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (out < 0 || err < 0 || ::dup2(out, 1) < 0 || ::dup2(err, 2) < 0) ::_exit(126);
  if (o.file_size_limit >= 0) {
    // A "full disk": writes past the limit fail with EFBIG once SIGXFSZ is ignored.
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit rl{};
    rl.rlim_cur = rl.rlim_max = static_cast<rlim_t>(o.file_size_limit);
    if (::setrlimit(RLIMIT_FSIZE, &rl) != 0) ::_exit(126);
  }
  ::execv(argv[0], argv.data());
  ::_exit(127);
}

/// Waits for the child; returns its exit code, or 1000 + signal when a signal killed it.
inline int wait_exit(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 1000 + WTERMSIG(status);
  return -1;
}

struct Result {
  int code = -1;  ///< exit code, or 1000 + signal
  std::string out, err;
};

/// Runs the binary to completion. `scratch` is a folder for the captured streams.
inline Result run(const std::vector<std::string>& args, const std::filesystem::path& scratch,
                  const std::string& cwd = "", long long file_size_limit = -1) {
  ChildOptions o;
  o.cwd = cwd;
  o.stdout_file = (scratch / "child.stdout").string();
  o.stderr_file = (scratch / "child.stderr").string();
  o.file_size_limit = file_size_limit;
  Result r;
  r.code = wait_exit(spawn(args, o));
  r.out = read_all(o.stdout_file);
  r.err = read_all(o.stderr_file);
  std::filesystem::remove(o.stdout_file);
  std::filesystem::remove(o.stderr_file);
  return r;
}

/// Polls `ready` every 5 ms until it holds (true) or `give_up_s` passed (false). The limit is a
/// safety net against a hung child, not a timing assertion.
inline bool wait_until(const std::function<bool()>& ready, double give_up_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(give_up_s);
  while (std::chrono::steady_clock::now() < end) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace dmiasim::testing_subprocess

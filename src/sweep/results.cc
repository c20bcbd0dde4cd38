#include "sweep/results.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace dmiasim {

bool json_too_deep(std::string_view text, int max_depth) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (char c : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return true;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return false;
}

ResultsScan scan_results(std::string_view text) {
  ResultsScan s;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) {
      s.truncated_tail = true;  // written by a run that did not finish its write()
      break;
    }
    ++line_no;
    const std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    s.good_bytes = pos;
    if (line.empty()) continue;
    // nlohmann's parser recurses once per nesting level: a line nested 60,000 deep would overflow
    // the stack, so a line deeper than any result line is refused before it is parsed.
    if (json_too_deep(line, kMaxJsonDepth)) {
      s.bad_lines.push_back(line_no);
      continue;
    }
    nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object() || !j.contains("run_id") || !j["run_id"].is_string()) {
      s.bad_lines.push_back(line_no);
      continue;
    }
    if (s.ids.insert(j["run_id"].get<std::string>()).second) s.records.push_back(std::move(j));
  }
  return s;
}

ResultsScan read_results(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (::access(path.c_str(), F_OK) != 0) return {};
    throw SweepIoError("cannot read " + path + ": " + std::strerror(errno));
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw SweepIoError("cannot read " + path);
  return scan_results(buf.str());
}

ResultsAppender::ResultsAppender(const std::string& path, bool fsync_each) : path_(path), fsync_each_(fsync_each) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw SweepIoError("cannot open " + path + ": " + std::strerror(errno));
  auto fail = [&](const std::string& what, int err) {
    ::close(fd_);
    fd_ = -1;
    return SweepIoError(what + " " + path + ": " + std::strerror(err));
  };
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    if (err == EWOULDBLOCK) {
      ::close(fd_);
      fd_ = -1;
      throw SweepIoError(path + " is locked by another running sweep; give each sweep its own --out");
    }
    throw fail("cannot lock", err);
  }
  std::string text;
  char buf[1 << 16];
  for (off_t at = 0;;) {
    const ssize_t n = ::pread(fd_, buf, sizeof buf, at);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw fail("cannot read", errno);
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    at += n;
  }
  existing_ = scan_results(text);
  if (existing_.good_bytes != text.size() && ::ftruncate(fd_, static_cast<off_t>(existing_.good_bytes)) != 0) {
    throw fail("cannot truncate", errno);
  }
}

ResultsAppender::~ResultsAppender() {
  if (fd_ >= 0) ::close(fd_);  // also releases the flock
}

void ResultsAppender::append(const std::string& line) {
  const std::string text = line + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t done = 0;
  while (done < text.size()) {  // one write() unless the kernel returns short
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw SweepIoError("cannot write " + path_ + ": " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  if (fsync_each_ && ::fsync(fd_) != 0) throw SweepIoError("cannot fsync " + path_ + ": " + std::strerror(errno));
}

}  // namespace dmiasim

#include "sweep/results.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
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
    if (s.ids.insert(j["run_id"].get<std::string>()).second) {
      s.records.push_back(std::move(j));
      s.record_lines.push_back(line_no);
    }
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

namespace {
// Closes a descriptor on every way out of a reader.
struct FdCloser {
  int fd;
  ~FdCloser() {
    if (fd >= 0) ::close(fd);
  }
};
}  // namespace

bool for_each_line(const std::string& path,
                   const std::function<void(std::uint64_t, std::uint64_t, std::string_view)>& on_line) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw SweepIoError("cannot open " + path + ": " + std::strerror(errno));
  const FdCloser closer{fd};
  constexpr std::size_t kBlock = 1 << 20;
  std::string pending;             // the start of a line whose newline is not read yet
  std::uint64_t pending_at = 0;    // its offset
  std::uint64_t line_no = 0, read_total = 0;
  std::vector<char> block(kBlock);
  for (;;) {
    const ssize_t n = ::read(fd, block.data(), block.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw SweepIoError("cannot read " + path + ": " + std::strerror(errno));
    if (n == 0) break;
    const std::string_view chunk(block.data(), static_cast<std::size_t>(n));
    std::size_t pos = 0;
    while (pos < chunk.size()) {
      const std::size_t nl = chunk.find('\n', pos);
      if (nl == std::string_view::npos) {
        if (pending.empty()) pending_at = read_total + pos;
        pending.append(chunk.substr(pos));
        break;
      }
      ++line_no;
      if (pending.empty()) {
        on_line(line_no, read_total + pos, chunk.substr(pos, nl - pos));
      } else {
        pending.append(chunk.substr(pos, nl - pos));
        on_line(line_no, pending_at, pending);
        pending.clear();
      }
      pos = nl + 1;
    }
    read_total += static_cast<std::uint64_t>(n);
  }
  return !pending.empty();
}

std::string line_at(const std::string& path, std::uint64_t offset) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw SweepIoError("cannot open " + path + ": " + std::strerror(errno));
  const FdCloser closer{fd};
  std::string line;
  char buf[1 << 16];
  for (off_t at = static_cast<off_t>(offset);;) {
    const ssize_t n = ::pread(fd, buf, sizeof buf, at);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw SweepIoError("cannot read " + path + ": " + std::strerror(errno));
    if (n == 0) return line;
    const std::string_view chunk(buf, static_cast<std::size_t>(n));
    const std::size_t nl = chunk.find('\n');
    line.append(chunk.substr(0, nl));
    if (nl != std::string_view::npos) return line;
    at += n;
  }
}

std::string write_temp_beside(const std::string& dest, const std::string& text) {
  static std::atomic<unsigned> counter{0};
  std::random_device rd;
  const std::filesystem::path d(dest);
  const std::filesystem::path dir = d.parent_path().empty() ? std::filesystem::path(".") : d.parent_path();
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    char suffix[64];
    std::snprintf(suffix, sizeof suffix, ".tmp-%ld-%u-%08x", static_cast<long>(::getpid()), counter++, rd());
    // append(): GCC 12 gives a -Wrestrict false positive on `"." + name + suffix`.
    std::string name = ".";
    name.append(d.filename().string()).append(suffix);
    tmp = (dir / name).string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST) throw SweepIoError("cannot create a file in " + dir.string() + ": " + std::strerror(errno));
  }
  if (fd < 0) throw SweepIoError("cannot find a free temporary name in " + dir.string());
  auto fail = [&](int err) {
    ::unlink(tmp.c_str());
    return SweepIoError("cannot write " + dest + ": " + std::strerror(err));
  };
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw fail(err);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    throw fail(err);
  }
  if (::close(fd) != 0) throw fail(errno);
  return tmp;
}

void write_file_atomically(const std::string& dest, const std::string& text) {
  const std::string tmp = write_temp_beside(dest, text);
  if (::rename(tmp.c_str(), dest.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw SweepIoError("cannot rename onto " + dest + ": " + std::strerror(err));
  }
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
  existing_bytes_ = text.size();
}

void ResultsAppender::drop_torn_tail() {
  if (existing_.good_bytes != existing_bytes_ && ::ftruncate(fd_, static_cast<off_t>(existing_.good_bytes)) != 0) {
    throw SweepIoError("cannot truncate " + path_ + ": " + std::strerror(errno));
  }
  existing_bytes_ = existing_.good_bytes;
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

#include "lattice/pgm.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "lattice/lattice.h"

namespace dmiasim {

std::vector<std::uint8_t> pgm_bytes(const Lattice& lat) {
  const std::string header =
      "P5\n" + std::to_string(lat.width()) + " " + std::to_string(lat.height()) + "\n255\n";
  std::vector<std::uint8_t> out(header.begin(), header.end());
  out.reserve(header.size() + static_cast<std::size_t>(lat.size()));
  const auto& occ = lat.occupancy();
  for (int y = lat.height() - 1; y >= 0; --y) {  // PGM rows run top-down; lattice rows bottom-up
    const std::size_t row = static_cast<std::size_t>(y) * lat.width();
    for (int x = 0; x < lat.width(); ++x) out.push_back(occ[row + x] ? 255 : 0);
  }
  return out;
}

namespace {
[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
  throw std::runtime_error("cannot " + what + " " + path + ": " + std::strerror(err));
}
}  // namespace

void write_pgm(const Lattice& lat, const std::string& path) {
  const std::vector<std::uint8_t> bytes = pgm_bytes(lat);
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) fail("open", tmp, errno);
  const std::size_t written = std::fwrite(bytes.data(), 1, bytes.size(), f);
  const int write_err = errno;
  if (written != bytes.size()) {
    std::fclose(f);
    std::remove(tmp.c_str());
    fail("write", tmp, write_err);
  }
  if (std::fclose(f) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    fail("close", tmp, err);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    fail("rename " + tmp + " to", path, err);
  }
}

}  // namespace dmiasim

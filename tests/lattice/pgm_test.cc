#include "lattice/pgm.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "lattice/lattice.h"

namespace dmiasim {
namespace {

Lattice three_by_two() {
  Lattice lat(3, 2, 1.0);
  lat.set_static({0, 0}, true);  // bottom-left
  lat.add_dynamic(lat.index({2, 1}));  // top-right, a moving body
  return lat;
}

TEST(Pgm, BytesAreP5TopRowFirst) {
  const std::vector<std::uint8_t> bytes = pgm_bytes(three_by_two());
  const std::string header = "P5\n3 2\n255\n";
  ASSERT_EQ(bytes.size(), header.size() + 6);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + static_cast<long>(header.size())), header);
  const std::vector<std::uint8_t> pixels(bytes.begin() + static_cast<long>(header.size()), bytes.end());
  EXPECT_EQ(pixels, (std::vector<std::uint8_t>{0, 0, 255, 255, 0, 0}));
}

TEST(Pgm, WritesTheFileAndLeavesNoTemporary) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "dmiasim_pgm_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "lat.pgm").string();
  write_pgm(three_by_two(), path);
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(file, pgm_bytes(three_by_two()));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::filesystem::remove_all(dir);
}

TEST(Pgm, FailureNamesThePathAndTheReason) {
  const std::string path = "/nonexistent-dmiasim-dir/lat.pgm";
  try {
    write_pgm(three_by_two(), path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("/nonexistent-dmiasim-dir/lat.pgm"), std::string::npos) << msg;
    EXPECT_NE(msg.find("No such file or directory"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace dmiasim

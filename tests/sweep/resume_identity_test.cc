// A sweep's resume identity covers every file a scenario can name (README, `dmiasim sweep`:
// "the SHA-256 of every input file: the scenario, and the maps of each kind and the image a ROS map
// YAML names, for the scenario and every --set value"). For each kind of map, through the real
// binary: an unchanged file resumes, the same bytes written again resume, and one changed byte
// refuses the resume with exit 2, naming that file and leaving results.jsonl as it was.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../app/subprocess.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;
namespace sp = testing_subprocess;

// A 4 x 4 binary PGM, all free but pixel 5, which is `centre`.
std::string pgm(unsigned char centre) {
  std::string p = "P5\n4 4\n255\n";
  for (int i = 0; i < 16; ++i) p.push_back(static_cast<char>(i == 5 ? centre : 254));
  return p;
}

std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t c = 0xffffffffu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

void be32(std::string& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<char>((v >> s) & 0xff));
}

// The same 4 x 4 picture as a grayscale PNG (zlib stream of one stored deflate block).
std::string png(unsigned char centre) {
  std::string raw;
  for (int y = 0; y < 4; ++y) {
    raw.push_back(0);  // filter: none
    for (int x = 0; x < 4; ++x) raw.push_back(static_cast<char>(y * 4 + x == 5 ? centre : 254));
  }
  std::string z = "\x78\x01";
  z.push_back(1);  // final stored block
  z.push_back(static_cast<char>(raw.size() & 0xff));
  z.push_back(static_cast<char>(raw.size() >> 8));
  z.push_back(static_cast<char>(~raw.size() & 0xff));
  z.push_back(static_cast<char>((~raw.size() >> 8) & 0xff));
  z += raw;
  std::uint32_t a = 1, b = 0;
  for (unsigned char ch : raw) a = (a + ch) % 65521, b = (b + a) % 65521;
  be32(z, (b << 16) | a);
  std::string out = "\x89PNG\r\n\x1a\n";
  auto chunk = [&](const std::string& type, const std::string& data) {
    be32(out, static_cast<std::uint32_t>(data.size()));
    out += type + data;
    be32(out, crc32(type + data));
  };
  std::string ihdr;
  be32(ihdr, 4);
  be32(ihdr, 4);
  ihdr += std::string("\x08\x00\x00\x00\x00", 5);  // 8-bit grayscale, no interlace
  chunk("IHDR", ihdr);
  chunk("IDAT", z);
  chunk("IEND", "");
  return out;
}

std::string movingai(char centre) {
  std::string m = "type octile\nheight 4\nwidth 4\nmap\n";
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) m.push_back(y * 4 + x == 5 ? centre : '.');
    m.push_back('\n');
  }
  return m;
}

std::string ros_yaml(const std::string& image, double free_thresh) {
  return "image: " + image + "\nmode: trinary\nresolution: 1.0\norigin: [0, 0, 0]\nnegate: 0\n"
         "occupied_thresh: 0.65\nfree_thresh: " + std::to_string(free_thresh) + "\n";
}

class ResumeIdentity : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sweep_resume_identity_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "work" / "maps");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& rel, const std::string& text) {
    std::ofstream(dir_ / "work" / rel, std::ios::binary | std::ios::trunc) << text;
  }
  std::string results() { return sp::read_all((dir_ / "work" / "s" / "results.jsonl").string()); }
  sp::Result sweep(const std::string& seeds, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {"sweep", "scenario.yaml", "--out", "s", "--seeds", seeds, "-q", "--jobs", "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    return sp::run(args, dir_, (dir_ / "work").string());
  }
  // Sweeps seeds 1-2, resumes with 1-3 unchanged and with `same` rewritten byte for byte, then
  // writes `changed` to `file` and expects the resume with 1-4 refused, naming `file` only.
  void expect_identity(const std::string& file, const std::string& same, const std::string& changed,
                       const std::vector<std::string>& extra = {}) {
    const sp::Result first = sweep("1-2", extra);
    ASSERT_EQ(first.code, 0) << first.err;
    write(file, same);
    const sp::Result again = sweep("1-3", extra);
    ASSERT_EQ(again.code, 0) << "the same bytes must resume: " << again.err;
    const std::string before = results();
    write(file, changed);
    const sp::Result r = sweep("1-4", extra);
    EXPECT_EQ(r.code, 2) << file << ": " << r.err;
    EXPECT_NE(r.err.find("holds results made from other input files (changed since: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_EQ(results(), before) << "a refused resume must leave results.jsonl as it was";
    write(file, same);  // put back: the folder is this sweep's again
    const sp::Result back = sweep("1-4", extra);
    EXPECT_EQ(back.code, 0) << back.err;
  }
  fs::path dir_;
};

constexpr const char* kTail = "robot: {start: [0, 0], goal: [3, 3]}\nplanner: {algorithm: astar}\n";

TEST_F(ResumeIdentity, AMovingAiMapFile) {
  write("maps/a.map", movingai('.'));
  write("scenario.yaml", std::string("map: {file: maps/a.map}\n") + kTail);
  expect_identity("maps/a.map", movingai('.'), movingai('@'));
}

TEST_F(ResumeIdentity, APgmImage) {
  write("maps/a.pgm", pgm(254));
  write("scenario.yaml", std::string("map: {image: maps/a.pgm}\n") + kTail);
  expect_identity("maps/a.pgm", pgm(254), pgm(0));
}

TEST_F(ResumeIdentity, APngImage) {
  write("maps/a.png", png(254));
  write("scenario.yaml", std::string("map: {image: maps/a.png}\n") + kTail);
  expect_identity("maps/a.png", png(254), png(0));
}

TEST_F(ResumeIdentity, TheYamlOfARosMap) {
  write("maps/a.png", png(254));
  write("maps/a.yaml", ros_yaml("a.png", 0.196));
  write("scenario.yaml", std::string("map: {ros: maps/a.yaml}\n") + kTail);
  expect_identity("maps/a.yaml", ros_yaml("a.png", 0.196), ros_yaml("a.png", 0.25));
}

TEST_F(ResumeIdentity, ThePngImageOfARosMap) {
  write("maps/a.png", png(254));
  write("maps/a.yaml", ros_yaml("a.png", 0.196));
  write("scenario.yaml", std::string("map: {ros: maps/a.yaml}\n") + kTail);
  expect_identity("maps/a.png", png(254), png(0));
}

// A map that only a --set value names (not the scenario file's own) is an input too.
TEST_F(ResumeIdentity, AMapNamedOnlyByASetValue) {
  write("maps/a.map", movingai('.'));
  write("maps/b.pgm", pgm(254));
  write("scenario.yaml", std::string("map: {file: maps/a.map}\n") + kTail);
  expect_identity("maps/b.pgm", pgm(254), pgm(0), {"--set", "map={file: maps/a.map},{image: maps/b.pgm}"});
}

// The scenario file itself: one more step allowed is another sweep.
TEST_F(ResumeIdentity, TheScenarioFile) {
  const std::string text = std::string("lattice: {width: 4, height: 4}\nmax_steps: 100\n") + kTail;
  write("scenario.yaml", text);
  const sp::Result first = sweep("1-2");
  ASSERT_EQ(first.code, 0) << first.err;
  write("scenario.yaml", std::string("lattice: {width: 4, height: 4}\nmax_steps: 90\n") + kTail);
  const sp::Result r = sweep("1-3");
  EXPECT_EQ(r.code, 2) << r.err;
}

}  // namespace
}  // namespace dmiasim

// The PGM/PPM map reader: binary and plain, 8 and 16 bits, comments, and exact error messages.
#include "image/pnm.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace dmiasim::image {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

SampleImage decode(const std::string& s) {
  const auto b = bytes(s);
  return decode_pnm(b.data(), b.size(), "m.pgm");
}

std::string error_of(const std::string& s) {
  try {
    decode(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ImagePnm, BinaryPgmWithComments) {
  const SampleImage img = decode(std::string("P5\n# made by hand\n3 2 # w h\n255\n") + std::string("\x00\x80\xff\x01\x02\x03", 6));
  EXPECT_EQ(img.width, 3);
  EXPECT_EQ(img.height, 2);
  EXPECT_EQ(img.channels, 1);
  EXPECT_EQ(img.maxval, 255);
  EXPECT_EQ(img.samples, (std::vector<std::uint16_t>{0, 128, 255, 1, 2, 3}));
  EXPECT_EQ(img.sample(2, 0, 0), 255);  // row 0 is the top row of the file
  EXPECT_EQ(img.sample(0, 1, 0), 1);
}

TEST(ImagePnm, SixteenBitSamplesAreBigEndian) {
  const SampleImage img = decode(std::string("P5 2 1 65535\n") + std::string("\x12\x34\xff\xfe", 4));
  EXPECT_EQ(img.maxval, 65535);
  EXPECT_EQ(img.samples, (std::vector<std::uint16_t>{0x1234, 0xfffe}));
}

TEST(ImagePnm, SmallMaxvalKeepsItsScale) {
  const SampleImage img = decode(std::string("P5 2 1 15\n") + std::string("\x00\x0f", 2));
  EXPECT_EQ(img.maxval, 15);
  EXPECT_EQ(img.samples, (std::vector<std::uint16_t>{0, 15}));
}

TEST(ImagePnm, PlainPgmAndPpm) {
  const SampleImage g = decode("P2\n# plain\n2 2\n9\n0 9\n# a comment between rows\n4 5\n");
  EXPECT_EQ(g.samples, (std::vector<std::uint16_t>{0, 9, 4, 5}));
  EXPECT_EQ(g.maxval, 9);
  const SampleImage c = decode("P3 1 1 255 10 20 30");
  EXPECT_EQ(c.channels, 3);
  EXPECT_EQ(c.samples, (std::vector<std::uint16_t>{10, 20, 30}));
}

TEST(ImagePnm, ErrorsInTheHeaderNameLineAndColumn) {
  EXPECT_EQ(error_of("P7 1 1 255\n"),
            "m.pgm:1:1: unsupported Netpbm type P7; allowed: P5 or P2 (PGM, grey), P6 or P3 (PPM, colour); "
            "convert bitmaps (P1, P4) to PGM");
  EXPECT_EQ(error_of("P5\n4 x 255\n"),
            "m.pgm:2:3: expected the height (a decimal number), got 'x'; a PGM starts \"P5 <width> <height> "
            "<maxval>\" (or P2 for plain text)");
  EXPECT_EQ(error_of("P5\n4 4\n"),
            "m.pgm:3:1: the file ends where the maxval should be; a PGM starts \"P5 <width> <height> <maxval>\" "
            "(or P2 for plain text)");
  EXPECT_EQ(error_of("P5 4 4 0\n"), "m.pgm:1:8: the maxval is 0; allowed: 1 to 65535");
  EXPECT_EQ(error_of("P5 4 4 70000\n"), "m.pgm:1:8: the maxval is too large; allowed: 1 to 65535");
  EXPECT_EQ(error_of("P5 0 4 255\n"), "m.pgm:1:4: the width is 0; allowed: 1 to 16777216");
  EXPECT_EQ(error_of("P5 5000 5000 255\n"),
            "m.pgm:1:13: image is 5000 x 5000 pixels; allowed: at most 16777216 pixels (e.g. 4096 x 4096)");
  EXPECT_EQ(error_of("P54 4 255\n"),
            "m.pgm:1:3: unexpected '4' after the magic number P5; a PGM starts \"P5 <width> <height> <maxval>\" "
            "(or P2 for plain text)");
}

TEST(ImagePnm, TruncatedBinarySamplesNameTheByteOffset) {
  EXPECT_EQ(error_of(std::string("P5 4 4 255\n") + std::string(10, '\x01')),
            "m.pgm: truncated PGM: the samples start at byte 11 and need 16 bytes, the file has 10 (it ends at "
            "byte 21); the file is cut short; an image of 4 x 4 pixels with maxval 255 has 16 bytes of samples");
  EXPECT_EQ(error_of(std::string("P5 2 1 1000\n") + std::string("\x00\x10\x03\xe9", 4)),
            "m.pgm: sample 1001 at byte 14 is larger than the maxval 1000; samples are 0 to maxval");
}

TEST(ImagePnm, PlainSampleErrorsNameLineAndColumn) {
  EXPECT_EQ(error_of("P2 2 2 9\n0 1\n2 10\n"), "m.pgm:3:3: sample 10 is larger than the maxval 9; samples are 0 to maxval");
  EXPECT_EQ(error_of("P2 2 2 9\n0 1\n2\n"),
            "m.pgm:4:1: the file ends after 3 of 4 samples; an image of 2 x 2 pixels needs 4 samples");
  EXPECT_EQ(error_of("P2 2 1 9\n0 1 2\n"),
            "m.pgm:2:5: more data after the last of 2 samples; check the width and height in the header");
  EXPECT_EQ(error_of("P2 2 1 9\n0 a\n"),
            "m.pgm:2:3: expected the sample (a decimal number), got 'a'; a PGM starts \"P5 <width> <height> "
            "<maxval>\" (or P2 for plain text)");
}

class ImageFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dmiasim_image_test_" + std::string(
        ::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& content) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  std::string error_of_file(const std::string& path) {
    try {
      load_map_image(path, "shown.img");
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(ImageFileTest, DispatchesOnContentNotName) {
  const SampleImage img = load_map_image(write("looks.png", "P2 1 1 255 7"), "x");
  EXPECT_EQ(img.samples, (std::vector<std::uint16_t>{7}));
}

TEST_F(ImageFileTest, EmptyGarbageAndMissingFiles) {
  EXPECT_EQ(error_of_file(write("e.pgm", "")), "shown.img: empty file (0 bytes); give a PGM or PNG image");
  EXPECT_EQ(error_of_file(write("g.pgm", std::string("\x7f" "ELF\x02\x01", 6))),
            "shown.img: not a PGM or PNG image (it starts with the bytes 0x7f 0x45 0x4c 0x46); give a PGM (P5/P2) or "
            "PNG image");
  EXPECT_EQ(error_of_file((dir_ / "none.pgm").string()), "shown.img: cannot open the image; check the path and its permissions");
}

}  // namespace
}  // namespace dmiasim::image

// The PNG writer: round trips through libpng's reader, row order, determinism, and failures that
// must leave no file under the final name.
#include "render/image/png.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "render/image/compare.h"
#include "render/render_error.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

Image gradient(int w, int h, int channels, bool bottom_up) {
  Image img;
  img.width = w;
  img.height = h;
  img.channels = channels;
  img.bottom_up = bottom_up;
  img.data.resize(static_cast<std::size_t>(w * h * channels));
  for (int row = 0; row < h; ++row) {
    const int y = bottom_up ? h - 1 - row : row;  // the image row this storage row holds
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &img.data[static_cast<std::size_t>((row * w + x) * channels)];
      p[0] = static_cast<std::uint8_t>(x * 7);
      p[1] = static_cast<std::uint8_t>(y * 11);
      p[2] = static_cast<std::uint8_t>((x + y) * 3);
      if (channels == 4) p[3] = static_cast<std::uint8_t>(255 - x);
    }
  }
  return img;
}

class RenderPngTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dmiasim_png_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RenderPngTest, RgbRoundTripIsExact) {
  const Image src = gradient(37, 23, 3, false);
  const std::string path = (dir_ / "a.png").string();
  write_png_file(src, path);
  const Image back = read_png_file(path);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_EQ(back.channels, 3);
  EXPECT_EQ(back.data, src.data);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST_F(RenderPngTest, BottomUpBuffersAreFlipped) {
  const Image src = gradient(16, 9, 4, true);  // GL order
  const Image back = decode_png(encode_png(src, PngColour::Rgb));
  ASSERT_EQ(back.channels, 3);  // alpha dropped
  EXPECT_FALSE(back.bottom_up);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 16; ++x) {
      const Rgba a = src.at(x, y), b = back.at(x, y);
      ASSERT_EQ(a.r, b.r);
      ASSERT_EQ(a.g, b.g);
      ASSERT_EQ(a.b, b.b);
      ASSERT_EQ(b.a, 255);
    }
  EXPECT_EQ(back.at(0, 0).g, 0);      // the top row is y = 0
  EXPECT_EQ(back.at(0, 8).g, 8 * 11);
}

TEST_F(RenderPngTest, RgbaKeepsAlpha) {
  const Image src = gradient(20, 5, 4, false);
  const Image back = decode_png(encode_png(src, PngColour::Rgba));
  ASSERT_EQ(back.channels, 4);
  EXPECT_EQ(back.data, src.data);
  EXPECT_THROW(encode_png(gradient(4, 4, 3, false), PngColour::Rgba), RenderError);
}

TEST_F(RenderPngTest, SameImageGivesTheSameBytes) {
  const Image src = gradient(64, 48, 4, true);
  EXPECT_EQ(encode_png(src), encode_png(src));
  const std::string a = (dir_ / "a.png").string(), b = (dir_ / "b.png").string();
  write_png_file(src, a);
  write_png_file(src, b);
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  const std::string ba((std::istreambuf_iterator<char>(fa)), {}), bb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_FALSE(ba.empty());
  EXPECT_EQ(ba, bb);
}

TEST_F(RenderPngTest, OverwritesAnExistingFrame) {
  const std::string path = (dir_ / "f.png").string();
  write_png_file(gradient(8, 8, 3, false), path);
  write_png_file(gradient(9, 3, 3, false), path);
  EXPECT_EQ(read_png_file(path).width, 9);
}

TEST_F(RenderPngTest, MissingFolderThrowsWithThePathAndLeavesNoFile) {
  const std::string path = (dir_ / "no" / "such" / "dir" / "f.png").string();
  try {
    write_png_file(gradient(8, 8, 3, false), path);
    FAIL() << "no RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST_F(RenderPngTest, AFileInPlaceOfTheFolderThrows) {
  std::ofstream(dir_ / "plain").put('x');
  const std::string path = (dir_ / "plain" / "f.png").string();
  EXPECT_THROW(write_png_file(gradient(8, 8, 3, false), path), RenderError);
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(RenderPngTest, DiskFullThrowsAndLeavesNoFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  // The temporary name points at /dev/full, where every write fails with ENOSPC.
  const std::string path = (dir_ / "full.png").string();
  fs::create_symlink("/dev/full", path + ".tmp");
  try {
    write_png_file(gradient(300, 300, 3, false), path);
    FAIL() << "no RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(fs::symlink_status(path + ".tmp")));
}

TEST_F(RenderPngTest, BadImagesAndBadFilesThrow) {
  Image bad = gradient(4, 4, 3, false);
  bad.data.pop_back();
  EXPECT_THROW(encode_png(bad), RenderError);
  bad = gradient(4, 4, 3, false);
  bad.channels = 2;
  EXPECT_THROW(encode_png(bad), RenderError);
  EXPECT_THROW(read_png_file((dir_ / "absent.png").string()), RenderError);
  std::ofstream(dir_ / "junk.png") << "not a png";
  EXPECT_THROW(read_png_file((dir_ / "junk.png").string()), RenderError);
  EXPECT_THROW(decode_png({1, 2, 3}), RenderError);
}

TEST(RenderCompare, CountsPixelsBeyondTheTolerance) {
  Image a = gradient(10, 10, 3, false);
  Image b = gradient(10, 10, 4, true);  // same pixels, other layout
  ImageDiff d = compare_images(a, b, 0);
  EXPECT_TRUE(d.same_size);
  EXPECT_EQ(d.differing, 0);
  EXPECT_EQ(d.total, 100);
  a.data[0] = static_cast<std::uint8_t>(a.data[0] + 5);   // pixel (0,0), off by 5
  a.data[3] = static_cast<std::uint8_t>(a.data[3] + 20);  // pixel (1,0), off by 20
  d = compare_images(a, b, 5);
  EXPECT_EQ(d.differing, 1);
  EXPECT_EQ(d.max_channel_delta, 20);
  EXPECT_DOUBLE_EQ(d.differing_percent(), 1.0);
  EXPECT_FALSE(compare_images(a, gradient(10, 9, 3, false), 255).same_size);
}

TEST_F(RenderPngTest, GoldenCompareReportsMissingAndMatching) {
  const Image img = gradient(12, 12, 3, false);
  const std::string golden = (dir_ / "g.png").string();
  GoldenResult r = compare_with_golden(img, golden, 0, 0.0);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.golden_missing);
  write_png_file(img, golden);
  r = compare_with_golden(img, golden, 0, 0.0);
  EXPECT_TRUE(r.ok) << r.message;
  Image off = img;
  for (int i = 0; i < 6; ++i) off.data[static_cast<std::size_t>(i * 3)] = static_cast<std::uint8_t>(off.data[static_cast<std::size_t>(i * 3)] ^ 0x80);
  r = compare_with_golden(off, golden, 8, 5.0);  // 6 of 144 pixels = 4.2 %
  EXPECT_TRUE(r.ok) << r.message;
  r = compare_with_golden(off, golden, 8, 4.0);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("6 of 144"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace dmiasim

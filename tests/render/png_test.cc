// The PNG writer: round trips through libpng's reader, row order, determinism, and failures that
// must leave no file under the final name.
#include "render/image/png.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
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

// ---- the frame compressor (src/image/frame_deflate): images that take each of its paths ----

Image blank(int w, int h, int channels, bool bottom_up) {
  Image img;
  img.width = w;
  img.height = h;
  img.channels = channels;
  img.bottom_up = bottom_up;
  img.data.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * static_cast<std::size_t>(channels), 0);
  return img;
}

void set_px(Image& img, int x, int y, Rgba c) {  // y counted from the top
  const int row = img.bottom_up ? img.height - 1 - y : y;
  std::uint8_t* p = &img.data[(static_cast<std::size_t>(row) * static_cast<std::size_t>(img.width) +
                               static_cast<std::size_t>(x)) * static_cast<std::size_t>(img.channels)];
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
  if (img.channels == 4) p[3] = c.a;
}

/// A frame-like picture: a background, a grid every `cell` px, filled squares and a noisy patch
/// (the antialiased parts), so matches one pixel back, one row back and literals all occur.
Image frame_like(int w, int h, int channels, bool bottom_up, int cell, bool noisy = true) {
  Image img = blank(w, h, channels, bottom_up);
  std::mt19937 rng(7);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      Rgba c{250, 250, 247, 255};
      if (x % cell == 0 || y % cell == 0) c = {222, 222, 218, 255};
      if ((x / cell + 2 * (y / cell)) % 7 == 3) c = {58, 60, 68, 255};
      if (noisy && x > w / 3 && x < w / 2 && y > h / 3 && y < h / 2) {
        c = {static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng() % 4), 9, static_cast<std::uint8_t>(rng())};
      }
      set_px(img, x, y, c);
    }
  return img;
}

Image noise(int w, int h, int channels, unsigned seed) {
  Image img = blank(w, h, channels, false);
  std::mt19937 rng(seed);
  for (auto& b : img.data) b = static_cast<std::uint8_t>(rng());
  return img;
}

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

/// Adler-32 (RFC 1950), written out here so the test does not trust the encoder's.
std::uint32_t adler32(const std::vector<std::uint8_t>& bytes) {
  std::uint32_t a = 1, b = 0;
  for (std::uint8_t v : bytes) {
    a = (a + v) % 65521;
    b = (b + a) % 65521;
  }
  return (b << 16) | a;
}

/// Decodes `png` with libpng and checks the pixels, the zlib header and the Adler-32 of the raw
/// rows (libpng's inflate may not check it).
void expect_round_trip(const Image& src, PngColour colour) {
  const std::vector<std::uint8_t> png = encode_png(src, colour);
  const Image back = decode_png(png);
  const int oc = colour == PngColour::Rgb ? 3 : 4;
  ASSERT_EQ(back.width, src.width);
  ASSERT_EQ(back.height, src.height);
  ASSERT_EQ(back.channels, oc);
  std::vector<std::uint8_t> raw;  // the rows as the PNG stores them: filter byte 0 + pixels
  for (int y = 0; y < src.height; ++y) {
    raw.push_back(0);
    for (int x = 0; x < src.width; ++x) {
      const Rgba a = src.at(x, y), b = back.at(x, y);
      ASSERT_TRUE(a.r == b.r && a.g == b.g && a.b == b.b) << "pixel " << x << "," << y;
      if (oc == 4) {
        ASSERT_EQ(a.a, b.a) << "pixel " << x << "," << y;
      }
      raw.insert(raw.end(), {a.r, a.g, a.b});
      if (oc == 4) raw.push_back(a.a);
    }
  }
  const std::size_t idat = 8 + 25;  // signature, IHDR
  ASSERT_EQ(std::memcmp(png.data() + idat + 4, "IDAT", 4), 0);
  const std::uint32_t zlen = be32(png.data() + idat);
  ASSERT_GE(zlen, 6u);
  EXPECT_EQ(png[idat + 8], 0x78);
  EXPECT_EQ(((png[idat + 8] << 8) | png[idat + 9]) % 31, 0);
  EXPECT_EQ(be32(png.data() + idat + 8 + zlen - 4), adler32(raw));
}

TEST(RenderPngCompressor, FrameLikeImagesRoundTripExactly) {
  for (bool bottom_up : {false, true}) {
    SCOPED_TRACE(bottom_up ? "bottom-up" : "top-down");
    expect_round_trip(frame_like(203, 117, 4, bottom_up, 12), PngColour::Rgb);
    expect_round_trip(frame_like(203, 117, 4, bottom_up, 12), PngColour::Rgba);
    expect_round_trip(frame_like(64, 40, 3, bottom_up, 5), PngColour::Rgb);
  }
}

TEST(RenderPngCompressor, TinyFlatNoisyAndVeryWideImagesRoundTrip) {
  expect_round_trip(blank(1, 1, 3, false), PngColour::Rgb);
  expect_round_trip(blank(2, 1, 4, true), PngColour::Rgba);
  expect_round_trip(blank(1, 300, 3, false), PngColour::Rgb);  // rows one pixel wide
  expect_round_trip(blank(300, 200, 4, true), PngColour::Rgb);  // runs of 258 and rows repeating
  expect_round_trip(noise(97, 61, 3, 1), PngColour::Rgb);      // incompressible: stored blocks
  expect_round_trip(noise(300, 300, 4, 2), PngColour::Rgba);   // several stored blocks (> 64 KiB)
  // 11000 px: a row is more than deflate's 32 KiB window, so only left matches apply.
  expect_round_trip(frame_like(11000, 3, 4, true, 9), PngColour::Rgb);
}

TEST(RenderPngCompressor, SkewedByteCountsStillGetCodesOfAtMost15Bits) {
  // Byte k occurs fib(k) times: an unlimited Huffman tree would be more than 15 levels deep.
  std::vector<std::uint8_t> bytes;
  std::uint64_t f0 = 1, f1 = 1;
  for (int k = 0; k < 27; ++k) {
    bytes.insert(bytes.end(), f0, static_cast<std::uint8_t>(k * 10 + 1));
    f0 = std::exchange(f1, f0 + f1);
  }
  std::shuffle(bytes.begin(), bytes.end(), std::mt19937(3));
  Image img = blank(static_cast<int>(bytes.size() / 3), 1, 3, false);
  std::copy(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(img.data.size()), img.data.begin());
  expect_round_trip(img, PngColour::Rgb);
}

TEST(RenderPngCompressor, FlatFramesCompressToAFractionOfAPercent) {
  // An 800 x 876 frame of background and grid is 2.1 MB of rows; runs and repeated rows make
  // it a few kilobytes (a matcher that found nothing would give 2.1 MB of stored blocks).
  const Image flat = frame_like(800, 876, 4, true, 25, /*noisy=*/false);
  EXPECT_LT(encode_png(flat).size(), 2'102'400u / 100);
  expect_round_trip(flat, PngColour::Rgb);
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

// The PNG map reader: grey, grey + alpha, RGB(A), 16 bits; damaged and truncated files name the
// byte where libpng stopped.
#include "image/png.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.h"

namespace dmiasim::image {
namespace {

SampleImage pattern(int w, int h, int channels, int maxval) {
  SampleImage img;
  img.width = w;
  img.height = h;
  img.channels = channels;
  img.maxval = maxval;
  for (int i = 0; i < w * h * channels; ++i) img.samples.push_back(static_cast<std::uint16_t>((i * 7919) % (maxval + 1)));
  return img;
}

std::string error_of(const std::vector<std::uint8_t>& b) {
  try {
    decode_png_map(b.data(), b.size(), "m.png");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// The byte offset of chunk `type`'s data (after its 4-byte length and 4-byte type).
std::size_t chunk_data(const std::vector<std::uint8_t>& png, const char* type) {
  std::size_t at = 8;
  while (at + 8 <= png.size()) {
    const std::size_t len = (std::size_t{png[at]} << 24) | (std::size_t{png[at + 1]} << 16) |
                            (std::size_t{png[at + 2]} << 8) | png[at + 3];
    if (std::string(png.begin() + static_cast<long>(at) + 4, png.begin() + static_cast<long>(at) + 8) == type) return at + 8;
    at += 12 + len;
  }
  return 0;
}

TEST(ImagePngMap, RoundTripsEveryColourTypeAndDepth) {
  for (int channels = 1; channels <= 4; ++channels) {
    for (int maxval : {255, 65535}) {
      const SampleImage src = pattern(13, 7, channels, maxval);
      const std::vector<std::uint8_t> png = encode_png_map(src);
      const SampleImage back = decode_png_map(png.data(), png.size(), "m.png");
      EXPECT_EQ(back.width, 13);
      EXPECT_EQ(back.height, 7);
      EXPECT_EQ(back.channels, channels);
      EXPECT_EQ(back.maxval, maxval);
      EXPECT_EQ(back.samples, src.samples) << channels << " channels, maxval " << maxval;
    }
  }
}

TEST(ImagePngMap, FramesWrittenByTheRendererReadBack) {
  Raster r;
  r.width = 2;
  r.height = 2;
  r.channels = 3;
  r.bottom_up = true;  // GL order: the first stored row is the bottom one
  r.data = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  const std::vector<std::uint8_t> png = encode_png(r, PngColour::Rgb);
  const SampleImage back = decode_png_map(png.data(), png.size(), "m.png");
  EXPECT_EQ(back.samples, (std::vector<std::uint16_t>{7, 8, 9, 10, 11, 12, 1, 2, 3, 4, 5, 6}));
}

TEST(ImagePngMap, TruncatedFileNamesItsEnd) {
  const std::vector<std::uint8_t> png = encode_png_map(pattern(64, 64, 1, 255));
  const std::size_t idat = chunk_data(png, "IDAT");
  ASSERT_GT(idat, 0u);
  const std::vector<std::uint8_t> cut(png.begin(), png.begin() + static_cast<long>(idat + 20));
  EXPECT_EQ(error_of(cut), "m.png: truncated PNG: the file ends at byte " + std::to_string(idat + 20) +
                               " in the image data; the file is cut short; copy or export it again");
  const std::vector<std::uint8_t> header_only(png.begin(), png.begin() + 20);
  EXPECT_EQ(error_of(header_only),
            "m.png: truncated PNG: the file ends at byte 20 in the header; the file is cut short; copy or export it again");
}

TEST(ImagePngMap, DamagedDataNamesTheByte) {
  const std::vector<std::uint8_t> good = encode_png_map(pattern(16, 16, 1, 255));
  const std::size_t idat = chunk_data(good, "IDAT");
  const std::size_t len = (std::size_t{good[idat - 6]} << 8) | good[idat - 5];
  std::vector<std::uint8_t> bad_crc = good;
  bad_crc[idat + len] ^= 0x5a;  // the chunk's CRC, right after its data
  EXPECT_EQ(error_of(bad_crc), "m.png: damaged PNG at byte " + std::to_string(idat + len + 4) +
                                   " (in the image data): IDAT: CRC error; the file is corrupt; export it again");
  std::vector<std::uint8_t> bad_data = good;
  bad_data[idat + 3] ^= 0x5a;  // inside the zlib stream: inflate fails before the CRC is read
  const std::string e = error_of(bad_data);
  EXPECT_EQ(e.rfind("m.png: damaged PNG at byte ", 0), 0u) << e;
  EXPECT_NE(e.find(" (in the image data): IDAT: "), std::string::npos) << e;
}

TEST(ImagePngMap, NotAPng) {
  const std::vector<std::uint8_t> b = {'P', '5', ' ', '1'};
  EXPECT_EQ(error_of(b), "m.png: not a PNG file (the first 8 bytes are not the PNG signature); give a PNG or PGM image");
}

}  // namespace
}  // namespace dmiasim::image

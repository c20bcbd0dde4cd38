#include "render/scene/font.h"

#include <gtest/gtest.h>

#include <set>
#include <vector>

namespace dmiasim {
namespace {

std::vector<std::uint8_t> rows_of(char c) {
  std::vector<std::uint8_t> r;
  for (int row = 0; row < font::kGlyphH; ++row) r.push_back(font::glyph_row(c, row));
  return r;
}

TEST(RenderFont, EveryPrintableGlyphHasInkAndIsDistinct) {
  std::set<std::uint64_t> seen;  // the 8 rows packed, one byte each
  for (int c = 33; c <= 126; ++c) {
    const auto rows = rows_of(static_cast<char>(c));
    int ink = 0;
    for (std::uint8_t r : rows) {
      EXPECT_LT(r, 32) << "glyph " << static_cast<char>(c) << " wider than 5 pixels";
      ink += __builtin_popcount(r);
    }
    EXPECT_GT(ink, 0) << "glyph " << static_cast<char>(c);
    std::uint64_t packed = 0;
    for (std::uint8_t r : rows) packed = (packed << 8) | r;
    EXPECT_TRUE(seen.insert(packed).second) << "glyph " << static_cast<char>(c) << " repeats another";
  }
  for (std::uint8_t r : rows_of(' ')) EXPECT_EQ(r, 0);
}

TEST(RenderFont, OnlyDescendersUseTheLastRow) {
  const std::string descenders = ",_gjpqy";
  for (int c = 32; c <= 126; ++c) {
    const bool uses = font::glyph_row(static_cast<char>(c), font::kGlyphH - 1) != 0;
    EXPECT_EQ(uses, descenders.find(static_cast<char>(c)) != std::string::npos) << static_cast<char>(c);
  }
}

TEST(RenderFont, KnownShapes) {
  // 'T': a full top bar, then the middle column.
  EXPECT_EQ(font::glyph_row('T', 0), 0b11111);
  for (int row = 1; row < 7; ++row) EXPECT_EQ(font::glyph_row('T', row), 0b00100);
  EXPECT_TRUE(font::glyph_pixel('L', 0, 0));
  EXPECT_FALSE(font::glyph_pixel('L', 4, 0));
  EXPECT_TRUE(font::glyph_pixel('L', 4, 6));
  EXPECT_EQ(font::glyph_row('-', 3), 0b11111);
}

TEST(RenderFont, OutOfRangeDrawsAsQuestionMarkAndWidths) {
  EXPECT_EQ(rows_of('\n'), rows_of('?'));
  EXPECT_EQ(rows_of(static_cast<char>(200)), rows_of('?'));
  EXPECT_EQ(font::glyph_row('A', -1), 0);
  EXPECT_EQ(font::glyph_row('A', font::kGlyphH), 0);
  EXPECT_EQ(font::text_width(""), 0);
  EXPECT_EQ(font::text_width("A"), 5);
  EXPECT_EQ(font::text_width("AB"), 11);
}

// The frame text: FreeType with DejaVu Sans on this machine (tools/setup installs both).
TEST(RenderFont, FreeTypeDrawsDejaVuSans) {
  EXPECT_TRUE(font::using_freetype()) << font::face_description();
  EXPECT_NE(font::face_description().find("DejaVu Sans"), std::string::npos) << font::face_description();
}

TEST(RenderFont, SizesFollowTheNominalSize) {
  EXPECT_EQ(font::line_px(13), 17);
  EXPECT_EQ(font::line_px(26), 33);
  EXPECT_GT(font::measure_px("danger signals 3", 26), font::measure_px("danger signals 3", 13));
  EXPECT_GT(font::measure_px("step 1000", 13), font::measure_px("step 1", 13));
  EXPECT_EQ(font::measure_px("", 13), 0);
}

int ink_in(const image::Raster& img, int x0, int y0, int x1, int y1) {
  int ink = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const bool dark = img.data[static_cast<std::size_t>((y * img.width + x) * 3)] < 128;
      if (dark && x >= x0 && x < x1 && y >= y0 && y < y1) ++ink;
      if (dark && !(x >= x0 && x < x1 && y >= y0 && y < y1)) ink -= 1000;  // ink outside the line
    }
  return ink;
}

TEST(RenderFont, DrawTextInksItsLineOnlyAndIsDeterministic) {
  image::Raster img;
  img.width = 200;
  img.height = 40;
  img.channels = 3;
  img.data.assign(200 * 40 * 3, 255);
  image::Raster again = img;
  font::draw_text(img, 10.0f, 5.0f, "Fig 7: gj", 16, {0, 0, 0, 255});
  font::draw_text(again, 10.0f, 5.0f, "Fig 7: gj", 16, {0, 0, 0, 255});
  EXPECT_EQ(img.data, again.data);
  const int w = font::measure_px("Fig 7: gj", 16);
  EXPECT_GT(ink_in(img, 10, 5, 10 + w + 1, 5 + font::line_px(16)), 40);
  // Antialiased: grey levels between paper and ink.
  int grey = 0;
  for (std::size_t i = 0; i < img.data.size(); i += 3) grey += img.data[i] > 30 && img.data[i] < 225 ? 1 : 0;
  EXPECT_GT(grey, 10);
  // Bottom-up storage (GL's): text at the image's top lands in the last stored rows.
  image::Raster up = img;
  up.bottom_up = true;
  up.data.assign(200 * 40 * 3, 255);
  font::draw_text(up, 10.0f, 0.0f, "TTT", 16, {0, 0, 0, 255});
  int top_ink = 0, bottom_ink = 0;
  for (int row = 0; row < 40; ++row)
    for (int x = 0; x < 200; ++x) {
      const bool dark = up.data[static_cast<std::size_t>((row * 200 + x) * 3)] < 128;
      (row >= 20 ? top_ink : bottom_ink) += dark ? 1 : 0;
    }
  EXPECT_GT(top_ink, 20);
  EXPECT_EQ(bottom_ink, 0);
  // Clipped at the edges: nothing, no crash.
  font::draw_text(up, -500.0f, -500.0f, "far away", 16, {0, 0, 0, 255});  // nothing, no crash
}

}  // namespace
}  // namespace dmiasim

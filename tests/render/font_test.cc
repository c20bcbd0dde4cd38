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

}  // namespace
}  // namespace dmiasim

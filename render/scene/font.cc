#include "render/scene/font.h"

#ifdef DMIASIM_HAVE_FREETYPE
#include <ft2build.h>
#include FT_FREETYPE_H
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

namespace dmiasim::font {
namespace {

// One glyph per line, 8 rows of 5 pixels, top row first; '#' is ink. Drawn by hand for dmiasim.
constexpr std::string_view kArt[95] = {
    /*   */ "..... ..... ..... ..... ..... ..... ..... .....",
    /* ! */ "..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#.. .....",
    /* " */ ".#.#. .#.#. .#.#. ..... ..... ..... ..... .....",
    /* # */ ".#.#. .#.#. ##### .#.#. ##### .#.#. .#.#. .....",
    /* $ */ "..#.. .#### #.#.. .###. ..#.# ####. ..#.. .....",
    /* % */ "##... ##..# ...#. ..#.. .#... #..## ...## .....",
    /* & */ ".##.. #..#. #.#.. .#... #.#.# #..#. .##.# .....",
    /* ' */ "..#.. ..#.. .#... ..... ..... ..... ..... .....",
    /* ( */ "...#. ..#.. .#... .#... .#... ..#.. ...#. .....",
    /* ) */ ".#... ..#.. ...#. ...#. ...#. ..#.. .#... .....",
    /* * */ "..... ..#.. #.#.# .###. #.#.# ..#.. ..... .....",
    /* + */ "..... ..#.. ..#.. ##### ..#.. ..#.. ..... .....",
    /* , */ "..... ..... ..... ..... ..... .##.. ..#.. .#...",
    /* - */ "..... ..... ..... ##### ..... ..... ..... .....",
    /* . */ "..... ..... ..... ..... ..... .##.. .##.. .....",
    /* / */ "..... ....# ...#. ..#.. .#... #.... ..... .....",
    /* 0 */ ".###. #...# #..## #.#.# ##..# #...# .###. .....",
    /* 1 */ "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###. .....",
    /* 2 */ ".###. #...# ....# ...#. ..#.. .#... ##### .....",
    /* 3 */ "##### ...#. ..#.. ...#. ....# #...# .###. .....",
    /* 4 */ "...#. ..##. .#.#. #..#. ##### ...#. ...#. .....",
    /* 5 */ "##### #.... ####. ....# ....# #...# .###. .....",
    /* 6 */ "..##. .#... #.... ####. #...# #...# .###. .....",
    /* 7 */ "##### ....# ...#. ..#.. .#... .#... .#... .....",
    /* 8 */ ".###. #...# #...# .###. #...# #...# .###. .....",
    /* 9 */ ".###. #...# #...# .#### ....# ...#. .##.. .....",
    /* : */ "..... .##.. .##.. ..... .##.. .##.. ..... .....",
    /* ; */ "..... .##.. .##.. ..... .##.. ..#.. .#... .....",
    /* < */ "...#. ..#.. .#... #.... .#... ..#.. ...#. .....",
    /* = */ "..... ..... ##### ..... ##### ..... ..... .....",
    /* > */ ".#... ..#.. ...#. ....# ...#. ..#.. .#... .....",
    /* ? */ ".###. #...# ....# ...#. ..#.. ..... ..#.. .....",
    /* @ */ ".###. #...# ....# .##.# #.#.# #.#.# .###. .....",
    /* A */ ".###. #...# #...# ##### #...# #...# #...# .....",
    /* B */ "####. #...# #...# ####. #...# #...# ####. .....",
    /* C */ ".###. #...# #.... #.... #.... #...# .###. .....",
    /* D */ "###.. #..#. #...# #...# #...# #..#. ###.. .....",
    /* E */ "##### #.... #.... ####. #.... #.... ##### .....",
    /* F */ "##### #.... #.... ####. #.... #.... #.... .....",
    /* G */ ".###. #...# #.... #.### #...# #...# .#### .....",
    /* H */ "#...# #...# #...# ##### #...# #...# #...# .....",
    /* I */ ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###. .....",
    /* J */ "..### ...#. ...#. ...#. ...#. #..#. .##.. .....",
    /* K */ "#...# #..#. #.#.. ##... #.#.. #..#. #...# .....",
    /* L */ "#.... #.... #.... #.... #.... #.... ##### .....",
    /* M */ "#...# ##.## #.#.# #.#.# #...# #...# #...# .....",
    /* N */ "#...# #...# ##..# #.#.# #..## #...# #...# .....",
    /* O */ ".###. #...# #...# #...# #...# #...# .###. .....",
    /* P */ "####. #...# #...# ####. #.... #.... #.... .....",
    /* Q */ ".###. #...# #...# #...# #.#.# #..#. .##.# .....",
    /* R */ "####. #...# #...# ####. #.#.. #..#. #...# .....",
    /* S */ ".#### #.... #.... .###. ....# ....# ####. .....",
    /* T */ "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#.. .....",
    /* U */ "#...# #...# #...# #...# #...# #...# .###. .....",
    /* V */ "#...# #...# #...# #...# #...# .#.#. ..#.. .....",
    /* W */ "#...# #...# #...# #.#.# #.#.# #.#.# .#.#. .....",
    /* X */ "#...# #...# .#.#. ..#.. .#.#. #...# #...# .....",
    /* Y */ "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#.. .....",
    /* Z */ "##### ....# ...#. ..#.. .#... #.... ##### .....",
    /* [ */ ".###. .#... .#... .#... .#... .#... .###. .....",
    /* \ */ "..... #.... .#... ..#.. ...#. ....# ..... .....",
    /* ] */ ".###. ...#. ...#. ...#. ...#. ...#. .###. .....",
    /* ^ */ "..#.. .#.#. #...# ..... ..... ..... ..... .....",
    /* _ */ "..... ..... ..... ..... ..... ..... ..... #####",
    /* ` */ ".#... ..#.. ...#. ..... ..... ..... ..... .....",
    /* a */ "..... ..... .###. ....# .#### #...# .#### .....",
    /* b */ "#.... #.... #.##. ##..# #...# #...# ####. .....",
    /* c */ "..... ..... .###. #.... #.... #...# .###. .....",
    /* d */ "....# ....# .##.# #..## #...# #...# .#### .....",
    /* e */ "..... ..... .###. #...# ##### #.... .###. .....",
    /* f */ "..##. .#..# .#... ###.. .#... .#... .#... .....",
    /* g */ "..... ..... .#### #...# #...# .#### ....# .###.",
    /* h */ "#.... #.... #.##. ##..# #...# #...# #...# .....",
    /* i */ "..#.. ..... .##.. ..#.. ..#.. ..#.. .###. .....",
    /* j */ "...#. ..... ..##. ...#. ...#. ...#. #..#. .##..",
    /* k */ "#.... #.... #..#. #.#.. ##... #.#.. #..#. .....",
    /* l */ ".##.. ..#.. ..#.. ..#.. ..#.. ..#.. .###. .....",
    /* m */ "..... ..... ##.#. #.#.# #.#.# #...# #...# .....",
    /* n */ "..... ..... #.##. ##..# #...# #...# #...# .....",
    /* o */ "..... ..... .###. #...# #...# #...# .###. .....",
    /* p */ "..... ..... ####. #...# #...# ####. #.... #....",
    /* q */ "..... ..... .#### #...# #...# .#### ....# ....#",
    /* r */ "..... ..... #.##. ##..# #.... #.... #.... .....",
    /* s */ "..... ..... .###. #.... .###. ....# ####. .....",
    /* t */ ".#... .#... ###.. .#... .#... .#..# ..##. .....",
    /* u */ "..... ..... #...# #...# #...# #..## .##.# .....",
    /* v */ "..... ..... #...# #...# #...# .#.#. ..#.. .....",
    /* w */ "..... ..... #...# #...# #.#.# #.#.# .#.#. .....",
    /* x */ "..... ..... #...# .#.#. ..#.. .#.#. #...# .....",
    /* y */ "..... ..... #...# #...# #...# .#### ....# .###.",
    /* z */ "..... ..... ##### ...#. ..#.. .#... ##### .....",
    /* { */ "...#. ..#.. ..#.. .#... ..#.. ..#.. ...#. .....",
    /* | */ "..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#.. .....",
    /* } */ ".#... ..#.. ..#.. ...#. ..#.. ..#.. .#... .....",
    /* ~ */ "..... ..... .#... #.#.# ...#. ..... ..... .....",
};

using Bits = std::array<std::array<std::uint8_t, kGlyphH>, 95>;

// Packs the art into 5-bit rows at compile time; a malformed line fails the build.
consteval Bits pack() {
  Bits out{};
  for (int g = 0; g < 95; ++g) {
    const std::string_view art = kArt[g];
    if (art.size() != kGlyphH * (kGlyphW + 1) - 1) throw "glyph art must be 8 groups of 5";
    for (int row = 0; row < kGlyphH; ++row) {
      std::uint8_t bits = 0;
      for (int col = 0; col < kGlyphW; ++col) {
        const char c = art[static_cast<std::size_t>(row * (kGlyphW + 1) + col)];
        if (c != '#' && c != '.') throw "glyph art uses only '#' and '.'";
        bits = static_cast<std::uint8_t>((bits << 1) | (c == '#' ? 1 : 0));
      }
      out[static_cast<std::size_t>(g)][static_cast<std::size_t>(row)] = bits;
    }
  }
  return out;
}

constexpr Bits kBits = pack();

}  // namespace

std::uint8_t glyph_row(char ch, int row) {
  if (row < 0 || row >= kGlyphH) return 0;
  int code = static_cast<unsigned char>(ch);
  if (code < 32 || code > 126) code = '?';
  return kBits[static_cast<std::size_t>(code - 32)][static_cast<std::size_t>(row)];
}

// ---- frame text ---------------------------------------------------------------------------

namespace {

constexpr const char* kDefaultFontFile = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// One rendered glyph: coverage rows, placed relative to the pen on the baseline.
struct Glyph {
  int left = 0;     ///< pixels right of the pen
  int top = 0;      ///< pixels above the baseline
  int width = 0, height = 0;
  int advance = 0;  ///< whole pixels
  std::vector<std::uint8_t> coverage;  ///< width * height, top row first
};

/// The process's font: FreeType with the face loaded once, or the bitmap font. Every call goes
/// through one mutex (sweep workers render frames on several threads); glyphs are cached per
/// (size, character) in a map, whose nodes never move, so a Glyph* stays valid.
class Fonts {
 public:
  static Fonts& get() {
    static Fonts f;
    return f;
  }

  bool freetype() const { return freetype_; }
  const std::string& description() const { return description_; }

  /// Pixels from a line's top to its baseline.
  int ascent_px(int size_px) {
    std::lock_guard<std::mutex> lock(mutex_);
    return ascent_locked(size_px);
  }

  const Glyph& glyph(int size_px, unsigned char ch) {
    if (ch < 32 || ch > 126) ch = '?';
    std::lock_guard<std::mutex> lock(mutex_);
    const auto key = std::make_pair(size_px, ch);
    auto it = cache_.find(key);
    if (it == cache_.end()) it = cache_.emplace(key, make_glyph(size_px, ch)).first;
    return it->second;
  }

 private:
  Fonts() {
    const char* env = std::getenv("DMIASIM_FONT");
    const std::string file = env != nullptr && *env != '\0' ? env : kDefaultFontFile;
    std::string why;
#ifdef DMIASIM_HAVE_FREETYPE
    if (FT_Init_FreeType(&library_) != 0) {
      why = "FreeType did not initialise";
      library_ = nullptr;
    } else if (FT_New_Face(library_, file.c_str(), 0, &face_) != 0) {
      why = "cannot load the font file " + file + " (install fonts-dejavu-core)";
      face_ = nullptr;
    } else {
      freetype_ = true;
      description_ = std::string(face_->family_name != nullptr ? face_->family_name : "?") + " (FreeType, " + file + ")";
    }
#else
    why = "this dmiasim was built without FreeType (install libfreetype-dev and reconfigure)";
    (void)file;
#endif
    if (!freetype_) {
      description_ = "bitmap font (" + why + ")";
      std::fprintf(stderr, "dmiasim: frame text: %s; using the built-in bitmap font\n", why.c_str());
    }
  }
  ~Fonts() {
#ifdef DMIASIM_HAVE_FREETYPE
    if (face_ != nullptr) FT_Done_Face(face_);
    if (library_ != nullptr) FT_Done_FreeType(library_);
#endif
  }

  /// The bitmap font's whole-pixel scale for a nominal size: 1 below 20 px, 2 below 30, ...
  static int bitmap_scale(int size_px) { return std::max(1, size_px / 10); }

  int ascent_locked(int size_px) {
#ifdef DMIASIM_HAVE_FREETYPE
    if (freetype_ && set_size(size_px)) return static_cast<int>((face_->size->metrics.ascender + 63) >> 6);
#endif
    const int s = bitmap_scale(size_px);
    return (line_px(size_px) - kGlyphH * s) / 2 + 7 * s;  // the 7-row body centred in the line
  }

#ifdef DMIASIM_HAVE_FREETYPE
  bool set_size(int size_px) {
    if (size_px == current_size_) return true;
    if (FT_Set_Pixel_Sizes(face_, 0, static_cast<FT_UInt>(size_px)) != 0) return false;
    current_size_ = size_px;
    return true;
  }
#endif

  Glyph make_glyph(int size_px, unsigned char ch) {
    Glyph g;
#ifdef DMIASIM_HAVE_FREETYPE
    if (freetype_ && set_size(size_px) && FT_Load_Char(face_, ch, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) == 0) {
      const FT_GlyphSlot slot = face_->glyph;
      const FT_Bitmap& bm = slot->bitmap;
      g.left = slot->bitmap_left;
      g.top = slot->bitmap_top;
      g.width = static_cast<int>(bm.width);
      g.height = static_cast<int>(bm.rows);
      g.advance = static_cast<int>((slot->advance.x + 32) >> 6);
      g.coverage.resize(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height));
      for (int y = 0; y < g.height; ++y) {
        const unsigned char* row = bm.buffer + static_cast<std::ptrdiff_t>(y) * bm.pitch;
        std::copy(row, row + g.width, g.coverage.begin() + static_cast<std::ptrdiff_t>(y) * g.width);
      }
      return g;
    }
#endif
    const int s = bitmap_scale(size_px);
    g.left = 0;
    g.top = 7 * s;  // rows 0..6 above the baseline, row 7 the descender
    g.width = kGlyphW * s;
    g.height = kGlyphH * s;
    g.advance = kAdvance * s;
    g.coverage.assign(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height), 0);
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        if (glyph_pixel(static_cast<char>(ch), x / s, y / s)) g.coverage[static_cast<std::size_t>(y * g.width + x)] = 255;
      }
    }
    return g;
  }

  std::mutex mutex_;
  std::map<std::pair<int, unsigned char>, Glyph> cache_;
  bool freetype_ = false;
  std::string description_;
#ifdef DMIASIM_HAVE_FREETYPE
  FT_Library library_ = nullptr;
  FT_Face face_ = nullptr;
  int current_size_ = -1;
#endif
};

}  // namespace

std::string face_description() { return Fonts::get().description(); }
bool using_freetype() { return Fonts::get().freetype(); }

int line_px(int size_px) { return (5 * std::max(1, size_px) + 3) / 4; }

int measure_px(std::string_view s, int size_px) {
  int w = 0;
  for (char c : s) w += Fonts::get().glyph(size_px, static_cast<unsigned char>(c)).advance;
  return w;
}

void draw_text(image::Raster& img, float x_px, float top_px, std::string_view s, int size_px, Rgba colour) {
  if (img.channels < 3 || img.width <= 0 || img.height <= 0) return;
  Fonts& fonts = Fonts::get();
  const int baseline = static_cast<int>(std::lround(top_px)) + fonts.ascent_px(size_px);
  int pen = static_cast<int>(std::lround(x_px));
  const auto ch = static_cast<std::size_t>(img.channels);
  for (char c : s) {
    const Glyph& g = fonts.glyph(size_px, static_cast<unsigned char>(c));
    for (int gy = 0; gy < g.height; ++gy) {
      const int y = baseline - g.top + gy;  // image row from the top
      if (y < 0 || y >= img.height) continue;
      const int row = img.bottom_up ? img.height - 1 - y : y;
      std::uint8_t* line = img.data.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(img.width) * ch;
      for (int gx = 0; gx < g.width; ++gx) {
        const int x = pen + g.left + gx;
        if (x < 0 || x >= img.width) continue;
        const unsigned cov = g.coverage[static_cast<std::size_t>(gy * g.width + gx)];
        if (cov == 0) continue;
        const unsigned a = (cov * colour.a + 127) / 255;
        std::uint8_t* p = line + static_cast<std::size_t>(x) * ch;
        const std::uint8_t src[3] = {colour.r, colour.g, colour.b};
        for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>((src[k] * a + p[k] * (255 - a) + 127) / 255);
      }
    }
    pen += g.advance;
  }
}

}  // namespace dmiasim::font

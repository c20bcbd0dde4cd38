#include "image/pnm.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "image/png.h"

namespace dmiasim::image {
namespace {

constexpr const char* kPnmFix = "a PGM starts \"P5 <width> <height> <maxval>\" (or P2 for plain text)";

// A cursor over the text part of a Netpbm file that knows its line and column.
class Cursor {
 public:
  Cursor(const std::uint8_t* b, std::size_t n, const std::string& file) : b_(b), n_(n), file_(file) {}

  bool at_end() const { return pos_ >= n_; }
  std::size_t pos() const { return pos_; }
  SourceLoc loc() const { return {file_, line_, col_}; }

  void advance() {
    if (b_[pos_] == '\n') {
      ++line_;
      col_ = 1;
    } else {
      ++col_;
    }
    ++pos_;
  }

  /// Skips whitespace and '#' comments (to the end of the line).
  void skip_space() {
    while (!at_end()) {
      const std::uint8_t c = b_[pos_];
      if (c == '#') {
        while (!at_end() && b_[pos_] != '\n' && b_[pos_] != '\r') advance();
      } else if (std::isspace(c)) {
        advance();
      } else {
        return;
      }
    }
  }

  /// A decimal number in [lo, hi] after optional whitespace; `what` names it in errors.
  long number(const char* what, long lo, long hi) {
    skip_space();
    const SourceLoc start = loc();
    if (at_end()) {
      throw InputError(start, "", std::string("the file ends where the ") + what + " should be", kPnmFix);
    }
    if (!std::isdigit(b_[pos_])) {
      throw InputError(start, "", std::string("expected the ") + what + " (a decimal number), got " + shown(b_[pos_]),
                       kPnmFix);
    }
    long v = 0;
    while (!at_end() && std::isdigit(b_[pos_])) {
      v = v * 10 + (b_[pos_] - '0');
      if (v > hi) {
        while (!at_end() && std::isdigit(b_[pos_])) advance();
        throw InputError(start, "", std::string("the ") + what + " is too large", range(lo, hi));
      }
      advance();
    }
    if (!at_end() && !std::isspace(b_[pos_]) && b_[pos_] != '#') {
      throw InputError(loc(), "", std::string("unexpected ") + shown(b_[pos_]) + " after the " + what, kPnmFix);
    }
    if (v < lo) throw InputError(start, "", std::string("the ") + what + " is " + std::to_string(v), range(lo, hi));
    return v;
  }

  static std::string shown(std::uint8_t c) {
    char buf[16];
    if (c >= 0x20 && c < 0x7f) {
      std::snprintf(buf, sizeof buf, "'%c'", c);
    } else {
      std::snprintf(buf, sizeof buf, "byte 0x%02x", c);
    }
    return buf;
  }

 private:
  static std::string range(long lo, long hi) {
    return "allowed: " + std::to_string(lo) + " to " + std::to_string(hi);
  }

  const std::uint8_t* b_;
  std::size_t n_;
  std::size_t pos_ = 0;
  const std::string& file_;
  int line_ = 1, col_ = 1;
};

}  // namespace

bool is_pnm(const std::uint8_t* bytes, std::size_t size) {
  return size >= 2 && bytes[0] == 'P' && (bytes[1] == '2' || bytes[1] == '3' || bytes[1] == '5' || bytes[1] == '6');
}

SampleImage decode_pnm(const std::uint8_t* bytes, std::size_t size, const std::string& file) {
  if (size < 2 || bytes[0] != 'P') {
    throw InputError({file, 1, 1}, "", "not a PGM file (it does not start with P5 or P2)", kPnmFix);
  }
  const char kind = static_cast<char>(bytes[1]);
  if (!is_pnm(bytes, size)) {
    throw InputError({file, 1, 1}, "",
                     std::string("unsupported Netpbm type P") + (std::isprint(bytes[1]) ? std::string(1, kind) : "?"),
                     "allowed: P5 or P2 (PGM, grey), P6 or P3 (PPM, colour); convert bitmaps (P1, P4) to PGM");
  }
  const bool plain = kind == '2' || kind == '3';
  const int channels = kind == '3' || kind == '6' ? 3 : 1;
  Cursor c(bytes, size, file);
  c.advance();
  c.advance();
  if (!c.at_end() && !std::isspace(bytes[2]) && bytes[2] != '#') {
    throw InputError(c.loc(), "", "unexpected " + Cursor::shown(bytes[2]) + " after the magic number P" + kind, kPnmFix);
  }
  const long w = c.number("width", 1, kMaxMapPixels);
  const long h = c.number("height", 1, kMaxMapPixels);
  const SourceLoc size_loc = c.loc();
  if (static_cast<long long>(w) * h > kMaxMapPixels) {
    throw InputError(size_loc, "", "image is " + std::to_string(w) + " x " + std::to_string(h) + " pixels",
                     "allowed: at most 16777216 pixels (e.g. 4096 x 4096)");
  }
  const long maxval = c.number("maxval", 1, 65535);
  SampleImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.channels = channels;
  img.maxval = static_cast<int>(maxval);
  const std::size_t count = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * static_cast<std::size_t>(channels);
  // Every plain sample takes at least one byte of the file: a header that declares more is refused
  // before the samples are allocated (a 40-byte file must not allocate 16M samples); the binary
  // form checks its exact length below, also before allocating.
  if (plain && count > size - c.pos()) {
    throw InputError(size_loc, "",
                     "the header declares " + std::to_string(w) + " x " + std::to_string(h) + " pixels but only " +
                         std::to_string(size - c.pos()) + " bytes follow it",
                     "the file is cut short or its width and height are wrong; export it again");
  }
  if (plain) {
    img.samples.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      c.skip_space();
      if (c.at_end()) {
        throw InputError(c.loc(), "",
                         "the file ends after " + std::to_string(i) + " of " + std::to_string(count) + " samples",
                         "an image of " + std::to_string(w) + " x " + std::to_string(h) + " pixels needs " +
                             std::to_string(count) + " samples");
      }
      const SourceLoc at = c.loc();
      const long v = c.number("sample", 0, 65535);
      if (v > maxval) {
        throw InputError(at, "", "sample " + std::to_string(v) + " is larger than the maxval " + std::to_string(maxval),
                         "samples are 0 to maxval");
      }
      img.samples[i] = static_cast<std::uint16_t>(v);
    }
    c.skip_space();
    if (!c.at_end()) {
      throw InputError(c.loc(), "", "more data after the last of " + std::to_string(count) + " samples",
                       "check the width and height in the header");
    }
    return img;
  }

  // Binary: exactly one whitespace byte ends the header, then the raster.
  if (c.at_end() || !std::isspace(bytes[c.pos()])) {
    throw InputError(c.loc(), "", "the header does not end with a whitespace byte after the maxval", kPnmFix);
  }
  const std::size_t start = c.pos() + 1;
  const std::size_t bps = maxval < 256 ? 1 : 2;
  const std::size_t need = count * bps;
  const std::size_t have = size - start;
  if (have < need) {
    throw InputError({file, 0, 0}, "",
                     "truncated PGM: the samples start at byte " + std::to_string(start) + " and need " +
                         std::to_string(need) + " bytes, the file has " + std::to_string(have) + " (it ends at byte " +
                         std::to_string(size) + ")",
                     "the file is cut short; an image of " + std::to_string(w) + " x " + std::to_string(h) +
                         " pixels with maxval " + std::to_string(maxval) + " has " + std::to_string(need) +
                         " bytes of samples");
  }
  img.samples.resize(count);  // after the length check: a short file allocates nothing

  const std::uint8_t* p = bytes + start;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint16_t v = bps == 1 ? p[i] : static_cast<std::uint16_t>((p[2 * i] << 8) | p[2 * i + 1]);
    if (v > maxval) {
      throw InputError({file, 0, 0}, "",
                       "sample " + std::to_string(v) + " at byte " + std::to_string(start + i * bps) +
                           " is larger than the maxval " + std::to_string(maxval),
                       "samples are 0 to maxval");
    }
    img.samples[i] = v;
  }
  return img;
}

SampleImage load_map_image(const std::string& path, const std::string& shown) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({shown, 0, 0}, "", "cannot open the image", "check the path and its permissions");
  std::vector<std::uint8_t> bytes;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    bytes.insert(bytes.end(), buf, buf + in.gcount());
    if (bytes.size() > kMaxMapFileBytes) {
      throw InputError({shown, 0, 0}, "", "image file is larger than 67108864 bytes",
                       "allowed: at most 64 MiB (67108864 bytes)");
    }
  }
  if (bytes.empty()) throw InputError({shown, 0, 0}, "", "empty file (0 bytes)", "give a PGM or PNG image");
  if (is_png(bytes.data(), bytes.size())) return decode_png_map(bytes.data(), bytes.size(), shown);
  if (bytes[0] == 'P') return decode_pnm(bytes.data(), bytes.size(), shown);
  std::string first;
  for (std::size_t i = 0; i < std::min<std::size_t>(4, bytes.size()); ++i) {
    char b[8];
    std::snprintf(b, sizeof b, "%s0x%02x", i ? " " : "", bytes[i]);
    first += b;
  }
  throw InputError({shown, 0, 0}, "", "not a PGM or PNG image (it starts with the bytes " + first + ")",
                   "give a PGM (P5/P2) or PNG image");
}

}  // namespace dmiasim::image

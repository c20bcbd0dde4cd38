#include "image/png.h"

#include <libdeflate.h>
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "core/error.h"
#include "image/frame_deflate.h"

namespace dmiasim::image {
namespace {

// Plain data shared with libpng's callbacks (the map encoder and readers); nothing here has a destructor, so a longjmp out of
// libpng can never skip one.
struct ErrorState {
  char message[256] = "";
};

struct Sink {
  std::FILE* file = nullptr;                 // either a file ...
  std::vector<std::uint8_t>* bytes = nullptr;  // ... or memory
  int write_errno = 0;
};

[[noreturn]] void on_error(png_structp png, png_const_charp msg) {
  auto* st = static_cast<ErrorState*>(png_get_error_ptr(png));
  if (st != nullptr && st->message[0] == '\0') std::snprintf(st->message, sizeof st->message, "%s", msg);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

void on_write(png_structp png, png_bytep data, png_size_t n) {
  auto* sink = static_cast<Sink*>(png_get_io_ptr(png));
  bool failed = false;
  if (sink->file != nullptr) {
    errno = 0;
    if (std::fwrite(data, 1, n, sink->file) != n) {
      sink->write_errno = errno != 0 ? errno : EIO;
      failed = true;
    }
  } else {
    try {
      sink->bytes->insert(sink->bytes->end(), data, data + n);
    } catch (...) {
      sink->write_errno = ENOMEM;
      failed = true;
    }
  }
  // Raised outside the catch block: a longjmp must not leave a handler.
  if (failed) png_error(png, sink->write_errno == ENOMEM ? "out of memory" : "write failed");
}

void on_flush(png_structp png) {
  auto* sink = static_cast<Sink*>(png_get_io_ptr(png));
  if (sink->file != nullptr && std::fflush(sink->file) != 0) {
    sink->write_errno = errno != 0 ? errno : EIO;
    png_error(png, "write failed");
  }
}

// ---- the frame writer: the PNG container written here, its zlib stream by frame_deflate ------
// libpng cannot use another compressor, and its zlib was two thirds of a frame's cost; libdeflate's
// level 1 was still half of it (render/README.md). So frames get our own IHDR / IDAT / IEND around
// the zlib stream of frame_deflate.h, with libdeflate's CRC-32. One IDAT chunk per frame (a
// frame's compressed size is far below the 2^31 chunk limit).

/// Per-thread scratch: the buffers, kept between frames (no page faults from fresh 2 MB
/// allocations per frame).
struct FrameScratch {
  std::vector<std::uint8_t> filtered;  // rows, each a filter byte + pixels
  std::vector<std::uint8_t> png;       // the whole file in [0, png_size); never shrunk, so the
  std::size_t png_size = 0;            // next frame does not clear megabytes it will overwrite
};

FrameScratch& scratch() {
  thread_local FrameScratch s;
  return s;
}

void put_u32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}

/// Appends a chunk whose data is already at out[at + 8, at + 8 + len): length, type, CRC.
void close_chunk(std::vector<std::uint8_t>& out, std::size_t at, const char type[4], std::size_t len) {
  put_u32(out.data() + at, static_cast<std::uint32_t>(len));
  std::memcpy(out.data() + at + 4, type, 4);
  const auto crc = static_cast<std::uint32_t>(libdeflate_crc32(0, out.data() + at + 4, len + 4));
  put_u32(out.data() + at + 8 + len, crc);
}

void check_image(const Raster& img, PngColour colour, const std::string& what) {
  if (img.width <= 0 || img.height <= 0 || (img.channels != 3 && img.channels != 4) ||
      img.data.size() != static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) *
                             static_cast<std::size_t>(img.channels)) {
    throw ImageError(what + ": not a valid 8-bit RGB/RGBA image");
  }
  if (colour == PngColour::Rgba && img.channels != 4) {
    throw ImageError(what + ": RGBA output needs a 4-channel image");
  }
}

/// RGBA -> RGB for one row of `w` pixels. With SSSE3 (every x86-64 CPU since 2006, checked at
/// run time) 16 bytes of 4 pixels become 12 in one shuffle: at 800 px the scalar loop was a third
/// of the encoding time.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("ssse3"))) void drop_alpha_ssse3(const std::uint8_t* src, std::uint8_t* dst, std::size_t w) {
  const __m128i order = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
  std::size_t x = 0;
  // Each store writes 16 bytes of which 12 are kept; the next store overwrites the other 4, and
  // the last 5 pixels of the row are left to the scalar loop so nothing is written past it.
  for (; x + 5 < w; x += 4) {
    const __m128i px = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + 4 * x));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + 3 * x), _mm_shuffle_epi8(px, order));
  }
  for (; x < w; ++x) {
    dst[3 * x] = src[4 * x];
    dst[3 * x + 1] = src[4 * x + 1];
    dst[3 * x + 2] = src[4 * x + 2];
  }
}
#endif

void drop_alpha(const std::uint8_t* src, std::uint8_t* dst, std::size_t w) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  static const bool ssse3 = __builtin_cpu_supports("ssse3");
  if (ssse3) {
    drop_alpha_ssse3(src, dst, w);
    return;
  }
#endif
  for (std::size_t x = 0; x < w; ++x) {
    dst[3 * x] = src[4 * x];
    dst[3 * x + 1] = src[4 * x + 1];
    dst[3 * x + 2] = src[4 * x + 2];
  }
}

/// Filter type None on every row: with the run and row matches of frame_deflate.h, unfiltered
/// rows of a frame are what repeats (a pixel its left neighbour, a row the row above); filters
/// would turn those repeats into differences. Alpha dropped for RGB output, rows top first
/// whatever the storage order.
void filter_rows(const Raster& img, int out_channels, std::vector<std::uint8_t>& f) {
  const auto w = static_cast<std::size_t>(img.width);
  const auto h = static_cast<std::size_t>(img.height);
  const auto in_c = static_cast<std::size_t>(img.channels);
  const auto oc = static_cast<std::size_t>(out_channels);
  const std::size_t row_out = 1 + w * oc;
  f.resize(row_out * h);
  for (std::size_t y = 0; y < h; ++y) {
    const std::size_t src_row = img.bottom_up ? h - 1 - y : y;
    const std::uint8_t* src = img.data.data() + src_row * w * in_c;
    std::uint8_t* dst = f.data() + y * row_out;
    dst[0] = 0;  // filter None
    if (in_c == oc) {
      std::memcpy(dst + 1, src, w * oc);
    } else {  // RGBA in, RGB out
      drop_alpha(src, dst + 1, w);
    }
  }
}

/// The whole PNG file of `img` in s.png.
void encode_frame(const Raster& img, PngColour colour, const std::string& what, FrameScratch& s) {
  check_image(img, colour, what);
  const int oc = colour == PngColour::Rgb ? 3 : 4;
  filter_rows(img, oc, s.filtered);
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  const std::size_t ihdr_at = 8, idat_at = ihdr_at + 12 + 13;
  if (s.png.size() < idat_at + 8) s.png.resize(idat_at + 8);
  std::uint8_t* p = s.png.data();
  std::memcpy(p, kSignature, 8);
  std::uint8_t* ihdr = p + ihdr_at + 8;
  put_u32(ihdr, static_cast<std::uint32_t>(img.width));
  put_u32(ihdr + 4, static_cast<std::uint32_t>(img.height));
  ihdr[8] = 8;                   // bit depth
  ihdr[9] = oc == 3 ? 2 : 6;     // colour type: RGB or RGBA
  ihdr[10] = ihdr[11] = ihdr[12] = 0;  // deflate, adaptive filtering, no interlace
  close_chunk(s.png, ihdr_at, "IHDR", 13);
  const std::size_t row_bytes = 1 + static_cast<std::size_t>(img.width) * static_cast<std::size_t>(oc);
  const std::size_t zlen = deflate_frame_rows(s.filtered.data(), s.filtered.size(), row_bytes,
                                              static_cast<std::size_t>(oc), s.png, idat_at + 8);
  const std::size_t iend_at = idat_at + 12 + zlen;
  if (s.png.size() < iend_at + 12) s.png.resize(iend_at + 12);
  close_chunk(s.png, idat_at, "IDAT", zlen);
  close_chunk(s.png, iend_at, "IEND", 0);
  s.png_size = iend_at + 12;
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Raster& img, PngColour colour) {
  FrameScratch& s = scratch();
  encode_frame(img, colour, "PNG encoding", s);
  return std::vector<std::uint8_t>(s.png.begin(), s.png.begin() + static_cast<std::ptrdiff_t>(s.png_size));
}

void write_png_file(const Raster& img, const std::string& path, PngColour colour) {
  const std::string tmp = path + ".tmp";
  const std::string what = "cannot write frame " + path;
  FrameScratch& s = scratch();
  encode_frame(img, colour, what, s);  // before the file exists: a bad image leaves nothing
  std::FILE* raw = std::fopen(tmp.c_str(), "wb");
  if (raw == nullptr) {
    throw ImageError(what + ": cannot create " + tmp + ": " + std::strerror(errno));
  }
  std::setvbuf(raw, nullptr, _IONBF, 0);  // one write of the whole file
  errno = 0;
  int err = 0;
  if (std::fwrite(s.png.data(), 1, s.png_size, raw) != s.png_size) err = errno != 0 ? errno : EIO;
  // Disk-full errors can surface only when the stream is closed.
  if (std::fclose(raw) != 0 && err == 0) err = errno != 0 ? errno : EIO;
  if (err != 0) {
    std::remove(tmp.c_str());
    throw ImageError(what + ": writing " + tmp + ": " + std::strerror(err));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw ImageError(what + ": renaming " + tmp + ": " + std::strerror(e));
  }
}

namespace {

// libpng's simplified reader handles its own longjmp; we only map its result.
Raster decode_with(png_image& pi, const std::string& what, const void* mem, std::size_t mem_size,
                  const char* file) {
  const int ok = file != nullptr ? png_image_begin_read_from_file(&pi, file)
                                 : png_image_begin_read_from_memory(&pi, mem, mem_size);
  if (!ok) {
    std::string msg = what + ": " + pi.message;
    png_image_free(&pi);
    throw ImageError(msg);
  }
  Raster img;
  img.width = static_cast<int>(pi.width);
  img.height = static_cast<int>(pi.height);
  img.channels = (pi.format & PNG_FORMAT_FLAG_ALPHA) != 0 ? 4 : 3;
  pi.format = img.channels == 4 ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
  img.data.resize(PNG_IMAGE_SIZE(pi));
  if (!png_image_finish_read(&pi, nullptr, img.data.data(), 0, nullptr)) {
    std::string msg = what + ": " + pi.message;
    png_image_free(&pi);
    throw ImageError(msg);
  }
  return img;
}

}  // namespace

Raster read_png_file(const std::string& path) {
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  return decode_with(pi, "cannot read PNG " + path, nullptr, 0, path.c_str());
}

Raster decode_png(const std::vector<std::uint8_t>& bytes) {
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  return decode_with(pi, "cannot decode PNG", bytes.data(), bytes.size(), nullptr);
}


namespace {

bool encode_sample_rows(Sink* sink, ErrorState* err, png_bytep* rows, int w, int h, int colour_type, int depth) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, err, on_error, on_warning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, sink, on_write, on_flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), depth, colour_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::vector<std::uint8_t> encode_png_map(const SampleImage& img) {
  if (img.width <= 0 || img.height <= 0 || img.channels < 1 || img.channels > 4 ||
      (img.maxval != 255 && img.maxval != 65535) ||
      img.samples.size() != static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) *
                                static_cast<std::size_t>(img.channels)) {
    throw ImageError("PNG encoding: not a valid map image (1-4 channels, maxval 255 or 65535)");
  }
  static const int kTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                               PNG_COLOR_TYPE_RGB_ALPHA};
  const std::size_t bps = img.maxval == 255 ? 1 : 2;
  std::vector<std::uint8_t> buf(img.samples.size() * bps);
  for (std::size_t i = 0; i < img.samples.size(); ++i) {
    if (bps == 1) {
      buf[i] = static_cast<std::uint8_t>(img.samples[i]);
    } else {
      buf[2 * i] = static_cast<std::uint8_t>(img.samples[i] >> 8);
      buf[2 * i + 1] = static_cast<std::uint8_t>(img.samples[i] & 0xff);
    }
  }
  const std::size_t stride = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.channels) * bps;
  std::vector<png_bytep> rows(static_cast<std::size_t>(img.height));
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = buf.data() + y * stride;
  std::vector<std::uint8_t> out;
  Sink sink;
  sink.bytes = &out;
  ErrorState err;
  if (!encode_sample_rows(&sink, &err, rows.data(), img.width, img.height, kTypes[img.channels - 1],
                          bps == 1 ? 8 : 16)) {
    throw ImageError(std::string("PNG encoding: ") + err.message);
  }
  return out;
}

// ---- the map reader: libpng's progressive-free low-level API over memory ---------------------

bool is_png(const std::uint8_t* bytes, std::size_t size) {
  return size >= 8 && png_sig_cmp(bytes, 0, 8) == 0;
}

namespace {

// Plain data only (see ErrorState): a longjmp out of libpng may pass through on_read.
struct MapSource {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::size_t pos = 0;     ///< bytes handed to libpng so far: where an error happened
  bool truncated = false;  ///< libpng asked for bytes past the end
  char message[256] = "";
};

[[noreturn]] void on_map_error(png_structp png, png_const_charp msg) {
  auto* src = static_cast<MapSource*>(png_get_error_ptr(png));
  if (src->message[0] == '\0') std::snprintf(src->message, sizeof src->message, "%s", msg);
  png_longjmp(png, 1);
}

void on_map_read(png_structp png, png_bytep out, png_size_t n) {
  auto* src = static_cast<MapSource*>(png_get_io_ptr(png));
  if (n > src->size - src->pos) {
    src->truncated = true;
    png_error(png, "truncated");
  }
  std::memcpy(out, src->data + src->pos, n);
  src->pos += n;
}

struct MapHeader {
  png_uint_32 width = 0, height = 0;
  int channels = 0, bit_depth = 0;
};

// Phase 1: signature, IHDR and the chunks before the image data; sets the transforms.
bool map_begin(png_structp png, png_infop info, MapHeader* h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, png_get_error_ptr(png), on_map_read);
  png_read_info(png, info);
  png_set_expand(png);  // palette -> RGB, tRNS -> alpha, 1/2/4-bit grey -> 8 bits
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  h->width = png_get_image_width(png, info);
  h->height = png_get_image_height(png, info);
  h->channels = png_get_channels(png, info);
  h->bit_depth = png_get_bit_depth(png, info);
  return true;
}

// Phase 2: the rows (the buffer is allocated by the caller between the phases).
bool map_rows(png_structp png, png_infop info, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

}  // namespace

SampleImage decode_png_map(const std::uint8_t* bytes, std::size_t size, const std::string& file) {
  if (!is_png(bytes, size)) {
    throw InputError({file, 0, 0}, "", "not a PNG file (the first 8 bytes are not the PNG signature)",
                     "give a PNG or PGM image");
  }
  MapSource src;
  src.data = bytes;
  src.size = size;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &src, on_map_error, on_warning);
  if (png == nullptr) throw ImageError("libpng could not start a reader");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw ImageError("libpng could not start a reader");
  }
  struct Guard {
    png_structp* png;
    png_infop* info;
    ~Guard() { png_destroy_read_struct(png, info, nullptr); }
  } guard{&png, &info};
  auto fail = [&](const char* phase) {
    if (src.truncated) {
      throw InputError({file, 0, 0}, "",
                       std::string("truncated PNG: the file ends at byte ") + std::to_string(size) + " in the " + phase,
                       "the file is cut short; copy or export it again");
    }
    throw InputError({file, 0, 0}, "",
                     std::string("damaged PNG at byte ") + std::to_string(src.pos) + " (in the " + phase + "): " + src.message,
                     "the file is corrupt; export it again");
  };
  MapHeader h;
  if (!map_begin(png, info, &h)) fail("header");
  const long long pixels = static_cast<long long>(h.width) * static_cast<long long>(h.height);
  if (pixels > kMaxMapPixels) {
    throw InputError({file, 0, 0}, "",
                     "image is " + std::to_string(h.width) + " x " + std::to_string(h.height) + " pixels",
                     "allowed: at most 16777216 pixels (e.g. 4096 x 4096)");
  }
  const std::size_t bps = h.bit_depth == 16 ? 2 : 1;
  const std::size_t stride = static_cast<std::size_t>(h.width) * static_cast<std::size_t>(h.channels) * bps;
  std::vector<std::uint8_t> buf(stride * h.height);
  std::vector<png_bytep> rows(h.height);
  for (png_uint_32 y = 0; y < h.height; ++y) rows[y] = buf.data() + y * stride;
  if (!map_rows(png, info, rows.data())) fail("image data");

  SampleImage img;
  img.width = static_cast<int>(h.width);
  img.height = static_cast<int>(h.height);
  img.channels = h.channels;
  img.maxval = h.bit_depth == 16 ? 65535 : 255;
  img.samples.resize(static_cast<std::size_t>(pixels) * static_cast<std::size_t>(h.channels));
  if (bps == 2) {
    for (std::size_t i = 0; i < img.samples.size(); ++i) {
      img.samples[i] = static_cast<std::uint16_t>((buf[2 * i] << 8) | buf[2 * i + 1]);  // PNG is big endian
    }
  } else {
    std::copy(buf.begin(), buf.end(), img.samples.begin());
  }
  return img;
}

}  // namespace dmiasim::image

#include "render/image/png.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>

#include "render/render_error.h"

namespace dmiasim {
namespace {

// Plain data shared with libpng's callbacks; nothing here has a destructor, so a longjmp out of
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

// The only frame with setjmp: C types only, and no variable changes between setjmp and longjmp.
bool encode_rows(Sink* sink, ErrorState* err, png_bytep* rows, int w, int h, int in_channels,
                 bool rgb_out) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, err, on_error, on_warning);
  if (png == nullptr) {
    std::snprintf(err->message, sizeof err->message, "libpng could not start a writer");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(err->message, sizeof err->message, "libpng could not start a writer");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, sink, on_write, on_flush);
  png_set_compression_level(png, 1);                           // PITFALLS: level 1 ...
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);    // ... with the UP filter only
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8,
               rgb_out ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  if (rgb_out && in_channels == 4) png_set_filler(png, 0, PNG_FILLER_AFTER);  // drops alpha bytes
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

std::vector<png_bytep> row_pointers(const Image& img) {
  const std::size_t stride = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.channels);
  std::vector<png_bytep> rows(static_cast<std::size_t>(img.height));
  auto* base = const_cast<std::uint8_t*>(img.data.data());  // libpng reads rows, never writes them
  for (int y = 0; y < img.height; ++y) {
    const int src = img.bottom_up ? img.height - 1 - y : y;
    rows[static_cast<std::size_t>(y)] = base + static_cast<std::size_t>(src) * stride;
  }
  return rows;
}

void check_image(const Image& img, PngColour colour, const std::string& what) {
  if (img.width <= 0 || img.height <= 0 || (img.channels != 3 && img.channels != 4) ||
      img.data.size() != static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) *
                             static_cast<std::size_t>(img.channels)) {
    throw RenderError(what + ": not a valid 8-bit RGB/RGBA image");
  }
  if (colour == PngColour::Rgba && img.channels != 4) {
    throw RenderError(what + ": RGBA output needs a 4-channel image");
  }
}

void encode_to(Sink& sink, const Image& img, PngColour colour, const std::string& what) {
  check_image(img, colour, what);
  std::vector<png_bytep> rows = row_pointers(img);
  ErrorState err;
  if (!encode_rows(&sink, &err, rows.data(), img.width, img.height, img.channels,
                   colour == PngColour::Rgb)) {
    std::string msg = what + ": " + err.message;
    if (sink.write_errno != 0) msg += std::string(" (") + std::strerror(sink.write_errno) + ")";
    throw RenderError(msg);
  }
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& img, PngColour colour) {
  std::vector<std::uint8_t> out;
  out.reserve(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) / 4 + 1024);
  Sink sink;
  sink.bytes = &out;
  encode_to(sink, img, colour, "PNG encoding");
  return out;
}

void write_png_file(const Image& img, const std::string& path, PngColour colour) {
  const std::string tmp = path + ".tmp";
  const std::string what = "cannot write frame " + path;
  std::FILE* raw = std::fopen(tmp.c_str(), "wb");
  if (raw == nullptr) {
    throw RenderError(what + ": cannot create " + tmp + ": " + std::strerror(errno));
  }
  std::unique_ptr<std::FILE, FileCloser> file(raw);
  std::setvbuf(raw, nullptr, _IOFBF, 1 << 20);  // fewer, larger writes
  try {
    Sink sink;
    sink.file = raw;
    encode_to(sink, img, colour, what);
    if (std::fflush(raw) != 0) throw RenderError(what + ": " + std::strerror(errno));
  } catch (...) {
    file.reset();
    std::remove(tmp.c_str());
    throw;
  }
  // Disk-full errors can surface only when the stream is closed.
  if (std::fclose(file.release()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw RenderError(what + ": closing " + tmp + ": " + std::strerror(e));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw RenderError(what + ": renaming " + tmp + ": " + std::strerror(e));
  }
}

namespace {

// libpng's simplified reader handles its own longjmp; we only map its result.
Image decode_with(png_image& pi, const std::string& what, const void* mem, std::size_t mem_size,
                  const char* file) {
  const int ok = file != nullptr ? png_image_begin_read_from_file(&pi, file)
                                 : png_image_begin_read_from_memory(&pi, mem, mem_size);
  if (!ok) {
    std::string msg = what + ": " + pi.message;
    png_image_free(&pi);
    throw RenderError(msg);
  }
  Image img;
  img.width = static_cast<int>(pi.width);
  img.height = static_cast<int>(pi.height);
  img.channels = (pi.format & PNG_FORMAT_FLAG_ALPHA) != 0 ? 4 : 3;
  pi.format = img.channels == 4 ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
  img.data.resize(PNG_IMAGE_SIZE(pi));
  if (!png_image_finish_read(&pi, nullptr, img.data.data(), 0, nullptr)) {
    std::string msg = what + ": " + pi.message;
    png_image_free(&pi);
    throw RenderError(msg);
  }
  return img;
}

}  // namespace

Image read_png_file(const std::string& path) {
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  return decode_with(pi, "cannot read PNG " + path, nullptr, 0, path.c_str());
}

Image decode_png(const std::vector<std::uint8_t>& bytes) {
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  return decode_with(pi, "cannot decode PNG", bytes.data(), bytes.size(), nullptr);
}

}  // namespace dmiasim

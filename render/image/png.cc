// Thin wrappers: the image module does the work; its ImageError becomes the renderer's RenderError.
#include "render/image/png.h"

#include <utility>

#include "render/render_error.h"

namespace dmiasim {
namespace {

Image to_image(image::Raster&& r) {
  Image img;
  static_cast<image::Raster&>(img) = std::move(r);
  return img;
}

template <typename F>
auto as_render_error(F&& f) {
  try {
    return f();
  } catch (const image::ImageError& e) {
    throw RenderError(e.what());
  }
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& img, PngColour colour) {
  return as_render_error([&] { return image::encode_png(img, colour); });
}

void write_png_file(const Image& img, const std::string& path, PngColour colour) {
  as_render_error([&] { image::write_png_file(img, path, colour); });
}

Image read_png_file(const std::string& path) {
  return as_render_error([&] { return to_image(image::read_png_file(path)); });
}

Image decode_png(const std::vector<std::uint8_t>& bytes) {
  return as_render_error([&] { return to_image(image::decode_png(bytes)); });
}

}  // namespace dmiasim

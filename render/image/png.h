// PNG files from frames: the renderer's face of the image module (src/image/png.h, the only
// includer of libpng), with the renderer's Image and RenderError.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "image/png.h"
#include "render/image/image.h"

namespace dmiasim {

using image::PngColour;

/// Encodes `img` (RGB or RGBA, either row order) to PNG bytes, top row first in the file.
/// An RGBA image written as Rgb drops its alpha. Throws RenderError.
std::vector<std::uint8_t> encode_png(const Image& img, PngColour colour = PngColour::Rgb);

/// Writes `img` to `path.tmp`, then renames it to `path`; on any failure (missing or unwritable
/// folder, disk full) removes the temporary file, leaves `path` untouched and throws RenderError
/// naming the path.
void write_png_file(const Image& img, const std::string& path, PngColour colour = PngColour::Rgb);

/// Decodes a PNG file to a top-down 8-bit image (RGB stays 3 channels, anything with alpha becomes
/// 4; palette and grey are expanded to RGB). For tests and golden compares. Throws RenderError.
Image read_png_file(const std::string& path);
Image decode_png(const std::vector<std::uint8_t>& bytes);

}  // namespace dmiasim

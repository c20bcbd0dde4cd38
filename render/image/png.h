// PNG files from frames (libpng; this module is its only includer). Written for speed: zlib level
// 1 and the UP filter only, which measured 3-4x faster than the defaults for our flat frames.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/image/image.h"

namespace dmiasim {

enum class PngColour { Rgb, Rgba };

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

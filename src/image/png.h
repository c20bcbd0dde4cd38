// PNG files (libpng and libdeflate; this module is the only includer of both). Frames are written
// by our own PNG container (IHDR, one IDAT, IEND) around the zlib stream of frame_deflate.h (our
// compressor for frames; libdeflate gives the checksums) of unfiltered rows: libpng's zlib and
// libdeflate's level 1 were most of a frame's cost.
// Maps are encoded and every PNG is read with libpng.
// The map reader keeps 16-bit samples and reports where in the file a damaged PNG stops.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "image/raster.h"

namespace dmiasim::image {

enum class PngColour { Rgb, Rgba };

/// Encodes `img` (RGB or RGBA, either row order) to PNG bytes, top row first in the file.
/// An RGBA image written as Rgb drops its alpha. Throws ImageError.
std::vector<std::uint8_t> encode_png(const Raster& img, PngColour colour = PngColour::Rgb);

/// Writes `img` to `path.tmp`, then renames it to `path`; on any failure (missing or unwritable
/// folder, disk full) removes the temporary file, leaves `path` untouched and throws ImageError
/// naming the path.
void write_png_file(const Raster& img, const std::string& path, PngColour colour = PngColour::Rgb);

/// Decodes a PNG file to a top-down 8-bit raster (RGB stays 3 channels, anything with alpha
/// becomes 4; palette and grey are expanded to RGB). For tests and golden compares. Throws ImageError.
Raster read_png_file(const std::string& path);
Raster decode_png(const std::vector<std::uint8_t>& bytes);

/// True when `bytes` starts with the 8-byte PNG signature.
bool is_png(const std::uint8_t* bytes, std::size_t size);

/// Decodes a PNG map image: grey, grey + alpha, RGB or RGBA (palette expanded, tRNS becomes
/// alpha, 1/2/4-bit grey scaled to 8 bits, 16-bit kept with maxval 65535). `file` names it in
/// errors: InputError "file: ... at byte N" (the offset where libpng stopped) for a damaged or
/// truncated file, or an image larger than kMaxMapPixels.
SampleImage decode_png_map(const std::uint8_t* bytes, std::size_t size, const std::string& file);

/// Encodes a map image (1 to 4 channels, maxval 255 or 65535) as an 8- or 16-bit PNG of the
/// matching colour type (grey, grey + alpha, RGB, RGBA). For tests and tools. Throws ImageError.
std::vector<std::uint8_t> encode_png_map(const SampleImage& img);

}  // namespace dmiasim::image

// Pixel buffers of the image module: 8-bit frames for the PNG writer, and decoded map images
// with samples of up to 16 bits for the occupancy readers.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace dmiasim::image {

/// An 8-bit interleaved pixel buffer (what the renderer reads back and the PNG writer takes).
struct Raster {
  int width = 0;
  int height = 0;
  int channels = 4;        ///< 3 (RGB) or 4 (RGBA) for the writer; the frame reader gives 3 or 4
  bool bottom_up = false;  ///< row 0 of `data` is the image's bottom row (GL's order)
  std::vector<std::uint8_t> data;  ///< width * height * channels bytes, rows tightly packed
};

/// A decoded map image: top row first, channels interleaved, samples in [0, maxval].
struct SampleImage {
  int width = 0;
  int height = 0;
  int channels = 1;   ///< 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  int maxval = 255;   ///< the sample value of white (and of opaque alpha)
  std::vector<std::uint16_t> samples;  ///< width * height * channels

  std::uint16_t sample(int x, int y, int c) const {
    return samples[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) *
                       static_cast<std::size_t>(channels) + static_cast<std::size_t>(c)];
  }
  bool has_alpha() const { return channels == 2 || channels == 4; }
};

/// Encoding or file-writing failures of the PNG writer (the renderer turns them into RenderError).
class ImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The largest map image read: the lattice's limit of 16,777,216 cells (e.g. 4096 x 4096).
inline constexpr long long kMaxMapPixels = 16'777'216;
/// The largest map image file read: 64 MiB, as for every map file.
inline constexpr std::uintmax_t kMaxMapFileBytes = 64u << 20;

}  // namespace dmiasim::image

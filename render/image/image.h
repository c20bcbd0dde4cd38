// A frame's pixels in memory, as the backend reads them back and the PNG writer takes them.
#pragma once

#include <cstdint>
#include <vector>

#include "render/scene/types.h"

namespace dmiasim {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 4;        ///< 3 (RGB) or 4 (RGBA), 8 bits each
  bool bottom_up = false;  ///< row 0 of `data` is the image's bottom row (GL's order)
  std::vector<std::uint8_t> data;  ///< width * height * channels bytes, rows tightly packed

  /// The pixel at column x, row y counted from the top, whatever the storage order.
  Rgba at(int x, int y) const {
    const int row = bottom_up ? height - 1 - y : y;
    const std::size_t i = (static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                           static_cast<std::size_t>(x)) * static_cast<std::size_t>(channels);
    return {data[i], data[i + 1], data[i + 2], channels == 4 ? data[i + 3] : std::uint8_t{255}};
  }
};

}  // namespace dmiasim

// A frame's pixels in memory, as the backend reads them back and the PNG writer takes them.
#pragma once

#include <cstdint>
#include <vector>

#include "image/raster.h"
#include "render/scene/types.h"

namespace dmiasim {

/// The image module's 8-bit raster (width, height, channels 3 or 4, bottom_up, data) with a
/// pixel accessor in the scene's colour type.
struct Image : image::Raster {

  /// The pixel at column x, row y counted from the top, whatever the storage order.
  Rgba at(int x, int y) const {
    const int row = bottom_up ? height - 1 - y : y;
    const std::size_t i = (static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                           static_cast<std::size_t>(x)) * static_cast<std::size_t>(channels);
    return {data[i], data[i + 1], data[i + 2], channels == 4 ? data[i + 3] : std::uint8_t{255}};
  }
};

}  // namespace dmiasim

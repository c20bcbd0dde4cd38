// Small value types of the scene stage: a colour and a pixel position.
#pragma once

#include <cstdint>

namespace dmiasim {

/// 8-bit RGBA; a = 255 is opaque.
struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend constexpr bool operator==(Rgba, Rgba) = default;
};

/// A point in image pixels: x grows right, y grows down, (0,0) is the top-left corner.
struct Px {
  float x = 0.0f;
  float y = 0.0f;
};

}  // namespace dmiasim

// The renderer's single error type, in its own header so the image and GL pieces can throw it
// without pulling in the model and snapshot headers.
#pragma once

#include <stdexcept>

namespace dmiasim {

/// OSMesa missing or failing, or a frame that could not be written: a clear message, never a crash.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dmiasim

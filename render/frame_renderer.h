// The renderer's boundary as the simulation sees it: a Snapshot in, a PNG file out.
// Nothing here names OpenGL or OSMesa; the backend behind it is chosen at create().
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "model/model.h"
#include "render/render_error.h"
#include "sim/snapshot.h"

namespace dmiasim {

/// Frame size for a model: width from OutputSpec (or pixels_per_cell), height by aspect ratio.
/// height_px = round(width_px * H / W) for the lattice plus a text strip below it (see
/// render/scene/layout.h: text_strip_px).
struct FrameSize {
  int width_px = 800;
  int height_px = 800;
};
FrameSize frame_size(const Model& model, const OutputSpec& out);

class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  /// Draws the snapshot and writes it as PNG to `path` (under a temporary name, then renamed).
  /// Throws RenderError.
  virtual void write_png(const Snapshot& snap, const std::string& path) = 0;
};

/// Creates the off-screen renderer (OSMesa backend). Creates the GL context; call only when
/// frames are wanted. Throws RenderError when no context can be made.
std::unique_ptr<FrameRenderer> make_frame_renderer(const Model& model, FrameSize size);

}  // namespace dmiasim

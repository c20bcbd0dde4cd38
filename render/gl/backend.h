// The rasterising backend behind the frame renderer: begin(size), draw(scene), read(pixels).
// This header names no GL type, so a second backend (EGL surfaceless, the successor of OSMesa
// once Mesa 25.1 drops it) can be added next to OSMesa without touching the callers.
#pragma once

#include <memory>
#include <string>

#include "render/frame_renderer.h"
#include "render/image/image.h"
#include "render/scene/scene.h"

namespace dmiasim {

/// How edges are smoothed. Msaa4: 4-sample renderbuffer resolved by a blit. Supersample2: drawn
/// at twice the size and box-filtered down by a linear blit. Feather: single-sample, lines and
/// circles carry 1 px alpha fringes (see tessellate.h). None: aliased.
enum class AntiAlias { None, Msaa4, Supersample2, Feather };
const char* to_string(AntiAlias aa);

struct BackendOptions {
  AntiAlias antialias = AntiAlias::Feather;  // the fastest smooth option measured (render/README.md)
};

class RenderBackend {
 public:
  virtual ~RenderBackend() = default;
  /// Makes the backend ready to draw a frame of `size` (resizing its targets when it changed).
  virtual void begin(FrameSize size) = 0;
  /// Clears to scene.background and draws every shape in order.
  virtual void draw(const Scene& scene) = 0;
  /// Reads the finished frame into `out` (RGBA; bottom_up says the row order).
  virtual void read(Image& out) = 0;
  /// E.g. "OSMesa, OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe, 4x MSAA".
  virtual std::string description() const = 0;
};

/// The OSMesa backend: an off-screen context (no X, no display). Sets LP_NUM_THREADS=0 before the
/// first context unless the environment already sets it. Throws RenderError when no context can
/// be made or GL fails.
std::unique_ptr<RenderBackend> make_osmesa_backend(const BackendOptions& options = {});

}  // namespace dmiasim

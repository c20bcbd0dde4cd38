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
/// Both sides are at most kMaxFrameSidePx: a frame that would be taller is made narrower (the
/// aspect ratio kept), so every valid lattice gets frames the GL can hold.
FrameSize frame_size(const Model& model, const OutputSpec& out);

/// The largest frame side: llvmpipe's GL_MAX_RENDERBUFFER_SIZE (and the width limit of
/// output.frame_width_px). make_frame_renderer checks the context's own limit before the run.
inline constexpr int kMaxFrameSidePx = 16384;

class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  /// Draws the snapshot and writes it as PNG to `path` (under a temporary name, then renamed).
  /// Throws RenderError.
  virtual void write_png(const Snapshot& snap, const std::string& path) = 0;
};

/// Creates the off-screen renderer (OSMesa backend). Creates the GL context and its frame-sized
/// targets; call only when frames are wanted. Throws RenderError when no context can be made or
/// the frame exceeds what the context can hold (so before a run, never after it).
std::unique_ptr<FrameRenderer> make_frame_renderer(const Model& model, FrameSize size);

/// Frames drawn on the calling thread (the GL context lives there), and their text composited,
/// PNG-encoded and written on one writer thread, through a bounded queue: the simulation and the
/// drawing of frame k+1 go on while frame k is finished. Files are written in submission order, each under `path.tmp` and
/// renamed when complete. After a failed write nothing more is written, and the next submit() or
/// finish() throws that RenderError.
class FramePipeline {
 public:
  virtual ~FramePipeline() = default;  ///< waits for the queued frames; their errors are dropped
  /// Draws `snap` now and queues its PNG for `path` (waits while `queue_depth` frames are queued).
  virtual void submit(const Snapshot& snap, const std::string& path) = 0;
  /// Waits until every submitted frame is on disk. Throws the first failed write's RenderError.
  virtual void finish() = 0;
};

/// The pipeline around make_frame_renderer's drawing. Throws RenderError like it.
std::unique_ptr<FramePipeline> make_frame_pipeline(const Model& model, FrameSize size, int queue_depth = 4);

}  // namespace dmiasim

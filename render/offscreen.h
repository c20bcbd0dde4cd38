// The frame renderer with its backend options exposed, for tests, benchmarks and tools that want
// to choose the antialiasing or reuse one backend for many frames.
#pragma once

#include <memory>

#include "render/frame_renderer.h"
#include "render/gl/backend.h"
#include "render/image/image.h"

namespace dmiasim {

/// The antialiasing make_frame_renderer(model, size) uses (see render/README.md for the numbers).
inline constexpr AntiAlias kDefaultAntiAlias = AntiAlias::Feather;

/// make_frame_renderer with explicit backend options.
std::unique_ptr<FrameRenderer> make_frame_renderer(const Model& model, FrameSize size,
                                                   const BackendOptions& options);

/// Scene -> pixels with `backend`: build_scene, begin, draw, read into `out`.
void render_frame(const Model& model, const Snapshot& snap, FrameSize size, RenderBackend& backend,
                  Image& out);

}  // namespace dmiasim

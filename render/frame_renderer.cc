#include "render/frame_renderer.h"

#include <exception>
#include <new>

#include "render/image/png.h"
#include "render/offscreen.h"
#include "render/scene/scene.h"

namespace dmiasim {

void render_frame(const Model& model, const Snapshot& snap, FrameSize size, RenderBackend& backend,
                  Image& out) {
  const Scene scene = build_scene(model, snap, size);
  backend.begin(size);
  backend.draw(scene);
  backend.read(out);
}

namespace {

class OffscreenFrameRenderer final : public FrameRenderer {
 public:
  OffscreenFrameRenderer(const Model& model, FrameSize size, const BackendOptions& options)
      : model_(model), size_(size), backend_(make_osmesa_backend(options)) {}

  void write_png(const Snapshot& snap, const std::string& path) override {
    try {
      render_frame(model_, snap, size_, *backend_, image_);
      write_png_file(image_, path, PngColour::Rgb);
    } catch (const RenderError&) {
      throw;
    } catch (const std::exception& e) {  // nothing leaves the renderer unconverted
      throw RenderError("frame " + path + ": " + e.what());
    }
  }

 private:
  Model model_;  // a copy: the renderer may outlive the caller's model
  FrameSize size_;
  std::unique_ptr<RenderBackend> backend_;
  Image image_;  // reused between frames
};

}  // namespace

std::unique_ptr<FrameRenderer> make_frame_renderer(const Model& model, FrameSize size,
                                                   const BackendOptions& options) {
  if (size.width_px <= 0 || size.height_px <= 0) throw RenderError("frame size must be positive");
  try {
    return std::make_unique<OffscreenFrameRenderer>(model, size, options);
  } catch (const RenderError&) {
    throw;
  } catch (const std::exception& e) {
    throw RenderError(std::string("cannot start the frame renderer: ") + e.what());
  }
}

std::unique_ptr<FrameRenderer> make_frame_renderer(const Model& model, FrameSize size) {
  BackendOptions options;
  options.antialias = kDefaultAntiAlias;
  return make_frame_renderer(model, size, options);
}

}  // namespace dmiasim

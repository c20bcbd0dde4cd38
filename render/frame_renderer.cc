#include "render/frame_renderer.h"

#include <algorithm>

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <new>
#include <thread>
#include <utility>
#include <vector>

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
  draw_texts(scene, out);
}

namespace {

class OffscreenFrameRenderer final : public FrameRenderer {
 public:
  OffscreenFrameRenderer(const Model& model, FrameSize size, const BackendOptions& options)
      : model_(model), size_(size), backend_(make_osmesa_backend(options)) {
    backend_->begin(size_);  // a frame the context cannot hold fails here, before the run
  }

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

class ThreadedFramePipeline final : public FramePipeline {
 public:
  ThreadedFramePipeline(const Model& model, FrameSize size, int depth)
      : model_(model), size_(size), depth_(static_cast<std::size_t>(std::max(1, depth))) {
    BackendOptions options;
    options.antialias = kDefaultAntiAlias;
    backend_ = make_osmesa_backend(options);
    backend_->begin(size_);  // a frame the context cannot hold fails here, before the run
    writer_ = std::thread([this] { write_loop(); });
  }

  ~ThreadedFramePipeline() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_writer_.notify_all();
    writer_.join();
  }

  void submit(const Snapshot& snap, const std::string& path) override {
    Image img;
    {
      // At most depth + 2 images exist (queued, being written, being drawn): a new 2.8 MB image
      // per frame while the writer is behind cost a zero fill and ~700 page faults each.
      std::unique_lock<std::mutex> lock(mutex_);
      wake_submitter_.wait(lock, [this] { return !free_.empty() || images_ < depth_ + 2 || !error_.empty(); });
      throw_if_failed();
      if (!free_.empty()) {
        img = std::move(free_.back());
        free_.pop_back();
      } else {
        ++images_;
      }
    }
    Scene texts;  // drawn onto the pixels by the writer thread, before encoding
    try {
      Scene scene = build_scene(model_, snap, size_);
      backend_->begin(size_);
      backend_->draw(scene);
      backend_->read(img);
      texts.width_px = scene.width_px;
      texts.height_px = scene.height_px;
      for (Shape& sh : scene.shapes) {
        if (sh.kind == DrawKind::Text) texts.shapes.push_back(std::move(sh));
      }
    } catch (const RenderError&) {
      give_back(std::move(img));
      throw;
    } catch (const std::exception& e) {
      give_back(std::move(img));
      throw RenderError("frame " + path + ": " + e.what());
    }
    std::unique_lock<std::mutex> lock(mutex_);
    wake_submitter_.wait(lock, [this] { return queue_.size() < depth_ || !error_.empty(); });
    throw_if_failed();
    queue_.push_back({std::move(img), std::move(texts), path});
    wake_writer_.notify_one();
  }

  void finish() override {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_submitter_.wait(lock, [this] { return (queue_.empty() && !busy_) || !error_.empty(); });
    throw_if_failed();
  }

 private:
  struct Job {
    Image image;
    Scene texts;  // the frame's Text shapes (draw_texts)
    std::string path;
  };

  void give_back(Image&& img) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(img));
  }

  void throw_if_failed() const {
    if (!error_.empty()) throw RenderError(error_);
  }

  void write_loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_writer_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and everything queued is written
      Job job = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
      lock.unlock();
      std::string failure;
      try {
        draw_texts(job.texts, job.image);
        write_png_file(job.image, job.path, PngColour::Rgb);
      } catch (const std::exception& e) {
        failure = e.what();
      }
      lock.lock();
      busy_ = false;
      if (!failure.empty() && error_.empty()) {
        error_ = failure;
        queue_.clear();  // nothing after a failed frame: the run ends with this error
      }
      free_.push_back(std::move(job.image));  // at most images_ of them
      wake_submitter_.notify_all();
    }
  }

  Model model_;
  FrameSize size_;
  std::size_t depth_;
  std::unique_ptr<RenderBackend> backend_;  // used on the submitting thread only
  std::mutex mutex_;
  std::condition_variable wake_writer_, wake_submitter_;
  std::deque<Job> queue_;
  std::vector<Image> free_;  // images handed back by the writer, reused (no per-frame allocation)
  std::size_t images_ = 0;   // images made so far (at most depth_ + 2)
  bool busy_ = false;        // the writer holds a job outside the lock
  bool stop_ = false;
  std::string error_;        // the first failed write
  std::thread writer_;       // last: started once everything above exists
};

}  // namespace

std::unique_ptr<FramePipeline> make_frame_pipeline(const Model& model, FrameSize size, int queue_depth) {
  if (size.width_px <= 0 || size.height_px <= 0) throw RenderError("frame size must be positive");
  try {
    return std::make_unique<ThreadedFramePipeline>(model, size, queue_depth);
  } catch (const RenderError&) {
    throw;
  } catch (const std::exception& e) {
    throw RenderError(std::string("cannot start the frame renderer: ") + e.what());
  }
}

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

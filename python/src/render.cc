// Frames: the off-screen renderer (OSMesa) for one simulation's model. Renderer.render() reuses
// its GL context; render_frame() (python/dmiasim/__init__.py) keeps one Renderer per simulation,
// so both cost one draw and a readback per frame, never a new context.
#include "sim.h"

#ifdef DMIASIM_HAVE_RENDER
#include "render/frame_renderer.h"
#include "render/offscreen.h"
#endif

namespace dmiasim::py_binding {

#ifdef DMIASIM_HAVE_RENDER
namespace {

FrameSize frame_size_for(const Model& m, std::optional<int> width_px) {
  OutputSpec out = m.spec.output;
  if (width_px) {
    if (*width_px < 16 || *width_px > 16384) bad_value("width_px", std::to_string(*width_px) + " is outside 16..16384");
    out.frame_width_px = *width_px;
    out.pixels_per_cell = 0;
  }
  return frame_size(m, out);
}

const PySimulation& as_simulation(const py::handle& o) {
  if (!py::isinstance<PySimulation>(o)) bad_type("simulation", "expected a dmiasim.Simulation", o);
  return o.cast<const PySimulation&>();
}

class PyRenderer {
 public:
  PyRenderer(std::shared_ptr<const Model> model, std::optional<int> width_px)
      : model_(std::move(model)), size_(frame_size_for(*model_, width_px)) {
    BackendOptions o;
    o.antialias = kDefaultAntiAlias;
    backend_ = make_osmesa_backend(o);
  }
  py::array render(const py::object& sim, std::optional<int> event) {
    draw(as_simulation(sim), event);
    py::array_t<std::uint8_t> a({image_.height, image_.width, 3});
    std::uint8_t* out = a.mutable_data();
    for (int y = 0; y < image_.height; ++y) {
      for (int x = 0; x < image_.width; ++x) {
        const Rgba c = image_.at(x, y);
        std::uint8_t* px = out + (static_cast<std::size_t>(y) * static_cast<std::size_t>(image_.width) + static_cast<std::size_t>(x)) * 3;
        px[0] = c.r;
        px[1] = c.g;
        px[2] = c.b;
      }
    }
    return a;
  }
  void write_png(const py::object& sim, const std::string& path, std::optional<int> event) {
    const Snapshot snap = snapshot(as_simulation(sim), event);
    if (!writer_) writer_ = make_frame_renderer(*model_, size_);
    py::gil_scoped_release release;
    writer_->write_png(snap, path);
  }
  int width_px() const { return size_.width_px; }
  int height_px() const { return size_.height_px; }
  const Model* model() const { return model_.get(); }

 private:
  Snapshot snapshot(const PySimulation& ps, std::optional<int> event) const {
    ps.check_readable("render");
    if (&ps.model() != model_.get()) {
      throw py::value_error("simulation: this Renderer was made for another model (after reset(seed) make a new one)");
    }
    const PlanEvent* ev = nullptr;
    if (event) {
      const auto& evs = ps.sim().events();
      if (*event < 0 || static_cast<std::size_t>(*event) >= evs.size()) {
        throw py::index_error("event: " + std::to_string(*event) + " is not an index into simulation.events (0.." +
                              std::to_string(static_cast<long>(evs.size()) - 1) + ")");
      }
      ev = &evs[static_cast<std::size_t>(*event)];
    }
    return ps.sim().snapshot(ev);
  }
  void draw(const PySimulation& ps, std::optional<int> event) {
    const Snapshot snap = snapshot(ps, event);
    py::gil_scoped_release release;
    render_frame(*model_, snap, size_, *backend_, image_);
  }

  std::shared_ptr<const Model> model_;
  FrameSize size_;
  std::unique_ptr<RenderBackend> backend_;
  std::unique_ptr<FrameRenderer> writer_;
  Image image_;
};

}  // namespace

void bind_render(py::module_& m) {
  py::class_<PyRenderer>(m, "Renderer", "The off-screen frame renderer (OSMesa) for one simulation's model; reuse it in a loop")
      .def(py::init([](const py::object& sim, std::optional<int> width_px) {
             return std::make_unique<PyRenderer>(as_simulation(sim).core->model, width_px);
           }),
           py::arg("simulation"), py::arg("width_px") = py::none(),
           "width_px: frame width (default the scenario's output.frame_width_px or pixels_per_cell)")
      .def("render", &PyRenderer::render, py::arg("simulation"), py::arg("event") = py::none(),
           "The frame as a (height, width, 3) uint8 array, top row first; event: an index into "
           "simulation.events to draw that event's danger points and old path")
      .def("write_png", &PyRenderer::write_png, py::arg("simulation"), py::arg("path"), py::arg("event") = py::none())
      .def_property_readonly("width_px", &PyRenderer::width_px)
      .def_property_readonly("height_px", &PyRenderer::height_px);
  // The renderer render_frame() and write_png() reuse: one per simulation, model and width.
  m.def("_renderer_for",
        [](py::object sim, std::optional<int> width_px) {
          as_simulation(sim);
          PySimulation& ps = sim.cast<PySimulation&>();
          const int w = width_px.value_or(0);
          if (!ps.renderer || ps.renderer_model != &ps.model() || ps.renderer_width != w) {
            ps.renderer = py::cast(std::make_unique<PyRenderer>(ps.core->model, width_px));
            ps.renderer_model = &ps.model();
            ps.renderer_width = w;
          }
          return ps.renderer;
        },
        py::arg("simulation"), py::arg("width_px") = py::none());
}
#else
void bind_render(py::module_&) {}
#endif

}  // namespace dmiasim::py_binding

// The Python module dmiasim (pybind11): scenarios, the simulation loop, every planner, the cost
// model F, Python planners in the loop, the compare engine and frames, named as the C++ side names
// them. python/dmiasim/__init__.py re-exports this extension (dmiasim._dmiasim) and adds nothing
// but documentation.
//
// Threads and the GIL: long C++ work (Simulation.run, compare, Planner.solve) runs with the GIL
// released; a Python planner's solve() takes it back for its call (PyPlanner). Every C++ object
// that holds a Python object takes the GIL to let it go (GilObject), since the loop may drop it
// with the GIL released.
//
// A Python exception inside a planner: PyPlanner keeps it (thread-local, the loop runs in the
// calling thread) and throws PlannerError; Simulation::run() ends the run with outcome
// planner_error (outputs of the steps so far are still written); the binding then raises the
// original Python exception. compare stops at the end of that run and raises it too.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "cost/cost.h"
#include "lattice/lattice.h"
#include "model/model.h"
#include "planner/astar/astar.h"
#include "planner/factory.h"
#include "planner/planner.h"
#include "scenario/loader.h"
#include "sim/compare.h"
#include "sim/outputs.h"
#include "sim/simulation.h"
#ifdef DMIASIM_HAVE_RENDER
#include "render/frame_renderer.h"
#include "render/offscreen.h"
#endif

#ifndef DMIASIM_VERSION
#define DMIASIM_VERSION "0.0.0"
#endif

namespace py = pybind11;

// ---- Cell <-> (x, y) ---------------------------------------------------------------------------
namespace pybind11::detail {
template <>
struct type_caster<dmiasim::Cell> {
  PYBIND11_TYPE_CASTER(dmiasim::Cell, const_name("tuple[int, int]"));
  bool load(handle src, bool) {
    if (!src || PyUnicode_Check(src.ptr()) || !PySequence_Check(src.ptr())) return false;
    const auto seq = reinterpret_borrow<sequence>(src);
    if (seq.size() != 2) return false;
    const object x = seq[0], y = seq[1];
    if (!PyIndex_Check(x.ptr()) || !PyIndex_Check(y.ptr())) return false;  // ints, numpy ints
    value.x = x.cast<int>();
    value.y = y.cast<int>();
    return true;
  }
  static handle cast(dmiasim::Cell c, return_value_policy, handle) {
    return make_tuple(c.x, c.y).release();
  }
};
}  // namespace pybind11::detail

namespace dmiasim {
namespace {

py::tuple vec_tuple(const Vec2& v) { return py::make_tuple(v.x(), v.y()); }

/// Holds a Python object; releases it with the GIL taken (the owner may die with the GIL released).
struct GilObject {
  py::object obj;
  explicit GilObject(py::object o) : obj(std::move(o)) {}
  GilObject(const GilObject&) = delete;
  GilObject& operator=(const GilObject&) = delete;
  ~GilObject() {
    if (!obj) return;
    py::gil_scoped_acquire gil;
    obj = py::object();
  }
};

// ---- The Python exception a planner raised, kept for the binding to raise again ----------------
thread_local std::optional<py::error_already_set> t_planner_exception;

void keep_planner_exception(py::error_already_set& e) {
  if (!t_planner_exception) t_planner_exception.emplace(std::move(e));
}

/// After the loop: raise what a Python planner raised (the original exception), if anything.
void raise_planner_exception() {
  if (!t_planner_exception) return;
  py::error_already_set e = std::move(*t_planner_exception);
  t_planner_exception.reset();
  throw e;
}

void forget_planner_exception() { t_planner_exception.reset(); }

std::string python_error_text(const py::error_already_set& e) {
  std::string type = "Exception";
  if (e.type()) type = py::str(e.type().attr("__name__"));
  std::string msg = e.value() ? std::string(py::str(e.value())) : std::string();
  return msg.empty() ? type : type + ": " + msg;
}

// ---- Overrides ---------------------------------------------------------------------------------
/// None, {key: value}, ["key=value", ...] or [(key, value), ...]. A value that is not a string is
/// written as JSON, which YAML reads as the same scalar or flow sequence ([5, 6], true, 0.5).
Overrides to_overrides(const py::object& o) {
  Overrides out;
  if (o.is_none()) return out;
  const py::object dumps = py::module_::import("json").attr("dumps");
  const auto value_text = [&](const py::handle& v) -> std::string {
    if (py::isinstance<py::str>(v)) return v.cast<std::string>();
    return dumps(v).cast<std::string>();
  };
  if (py::isinstance<py::dict>(o)) {
    for (const auto& [k, v] : o.cast<py::dict>()) out.emplace_back(py::str(k).cast<std::string>(), value_text(v));
    return out;
  }
  for (const py::handle item : o) {
    if (py::isinstance<py::str>(item)) {
      const std::string kv = item.cast<std::string>();
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) throw py::value_error("override '" + kv + "': expected KEY.PATH=VALUE");
      out.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else {
      const auto pair = item.cast<py::sequence>();
      if (pair.size() != 2) throw py::value_error("an override pair must be (key, value)");
      out.emplace_back(py::str(pair[0]).cast<std::string>(), value_text(pair[1]));
    }
  }
  return out;
}

py::object json_to_py(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// ---- Lattices from NumPy ----------------------------------------------------------------------
/// A lattice whose occupied cells are the non-zero entries of `occ` (shape (height, width), row 0
/// the bottom row, as Lattice::occupancy() and Simulation.lattice are laid out).
Lattice lattice_from_array(const py::array& a, double cell_m) {
  const auto occ = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!occ || occ.ndim() != 2) throw py::value_error("occupancy must be a 2-D array of shape (height, width)");
  const auto h = static_cast<int>(occ.shape(0)), w = static_cast<int>(occ.shape(1));
  if (w <= 0 || h <= 0) throw py::value_error("occupancy must not be empty");
  if (static_cast<long long>(w) * h > kMaxLatticeCells) throw py::value_error("occupancy has too many cells");
  Lattice lat(w, h, cell_m);
  const std::uint8_t* p = occ.data();
  for (int i = 0; i < w * h; ++i) {
    if (p[i] != 0) lat.set_static(lat.cell(i), true);
  }
  return lat;
}

/// A read-only (height, width) view of lattice bytes whose lifetime is tied to `owner`.
py::array byte_view(const std::vector<std::uint8_t>& v, int width, int height, py::handle owner) {
  py::array a(py::dtype::of<std::uint8_t>(), {height, width}, {width, 1}, v.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array byte_copy(const std::vector<std::uint8_t>& v, int width, int height) {
  py::array_t<std::uint8_t> a({height, width});
  std::memcpy(a.mutable_data(), v.data(), v.size());
  return a;
}

// ---- Requests ----------------------------------------------------------------------------------
/// PlanRequest as Python sees it. Either it owns its lattice, cost and memory (made in Python or by
/// Simulation.request()), or it borrows them from a planning event in progress: then it is valid
/// only during that solve() call (a planner that keeps it gets an error, never a dangling read).
struct PyRequest {
  PlanRequest req;
  std::shared_ptr<const Lattice> lattice;  // owned copies (empty when borrowed)
  std::shared_ptr<const CostModel> cost;
  std::shared_ptr<const Path> memory;
  bool live = true;

  const PlanRequest& get() const {
    if (!live) {
      throw std::runtime_error(
          "this PlanRequest belonged to a planning event that is over; use request.copy() inside solve() to keep one");
    }
    return req;
  }

  static std::shared_ptr<PyRequest> owned(Lattice lat, CostModel cost, Cell start, Cell goal, Path memory,
                                          DangerInfo danger, Termination term, long step) {
    auto r = std::make_shared<PyRequest>();
    r->lattice = std::make_shared<const Lattice>(std::move(lat));
    r->cost = std::make_shared<const CostModel>(cost);
    r->memory = std::make_shared<const Path>(std::move(memory));
    r->req.lattice = r->lattice.get();
    r->req.cost = r->cost.get();
    r->req.memory = r->memory.get();
    r->req.start = start;
    r->req.goal = goal;
    r->req.danger = std::move(danger);
    r->req.termination = term;
    r->req.step = step;
    return r;
  }

  std::shared_ptr<PyRequest> copy() const {
    const PlanRequest& q = get();
    return owned(*q.lattice, *q.cost, q.start, q.goal, q.memory != nullptr ? *q.memory : Path{}, q.danger,
                 q.termination, q.step);
  }
};

std::string check_text(PathCheck c) { return std::string(to_string(c)); }

PlanStatus parse_status(const std::string& s) {
  for (PlanStatus p : {PlanStatus::Exact, PlanStatus::Approximate, PlanStatus::Infeasible, PlanStatus::NoPath,
                       PlanStatus::Timeout, PlanStatus::InvalidStart, PlanStatus::InvalidGoal}) {
    if (to_string(p) == s) return p;
  }
  throw py::value_error("unknown plan status '" + s +
                        "': use exact, approximate, infeasible, no_path, timeout, invalid_start or invalid_goal");
}

// ---- Python planners -----------------------------------------------------------------------------
/// A Python object with solve(request) in the loop, used exactly as a built-in planner (behind the
/// same checking adapter, make_checked_planner). solve() may return a PlanResult, a path (a sequence
/// of (x, y) cells; status approximate) or None (no path).
class PyPlanner final : public Planner {
 public:
  PyPlanner(std::shared_ptr<GilObject> obj, std::string name) : obj_(std::move(obj)), name_(std::move(name)) {}
  ~PyPlanner() override {
    py::gil_scoped_acquire gil;
    solve_ = py::object();
    obj_.reset();
  }
  std::string_view name() const override { return name_; }

  PlanResult solve(const PlanRequest& request) override {
    py::gil_scoped_acquire gil;
    auto r = std::make_shared<PyRequest>();
    r->req = request;
    py::object pr = py::cast(r);
    try {
      if (!solve_) solve_ = obj_->obj.attr("solve");
      py::object out = solve_(pr);
      PlanResult res = to_result(out);
      r->live = false;
      return res;
    } catch (py::error_already_set& e) {
      r->live = false;
      const std::string text = python_error_text(e);
      keep_planner_exception(e);
      throw PlannerError("planner '" + name_ + "' raised at step " + std::to_string(request.step) + ": " + text);
    } catch (const std::exception& e) {  // a return value that is not a result, path or None
      r->live = false;
      throw PlannerError("planner '" + name_ + "' at step " + std::to_string(request.step) + ": " + e.what());
    }
  }

 private:
  static PlanResult to_result(const py::object& out) {
    if (out.is_none()) return PlanResult{};  // NoPath
    if (py::isinstance<PlanResult>(out)) return out.cast<PlanResult>();
    PlanResult res;
    try {
      res.path = out.cast<Path>();
    } catch (const py::cast_error&) {
      throw std::runtime_error("solve() returned a " + std::string(py::str(out.get_type().attr("__name__"))) +
                               "; return a PlanResult, a sequence of (x, y) cells or None");
    }
    res.status = res.path.empty() ? PlanStatus::NoPath : PlanStatus::Approximate;
    return res;
  }

  std::shared_ptr<GilObject> obj_;
  py::object solve_;
  std::string name_;
};

std::string python_planner_name(const py::object& obj) {
  if (py::hasattr(obj, "name")) {
    const py::object n = obj.attr("name");
    if (py::isinstance<py::str>(n)) return n.cast<std::string>();
  }
  return py::str(obj.get_type().attr("__name__")).cast<std::string>();
}

/// The factory behind a registered Python planner: one PyPlanner per run, after reset(seed).
PlannerFactory python_factory(py::object obj, const std::string& name) {
  if (!py::hasattr(obj, "solve")) throw py::type_error("planner '" + name + "' has no solve(request) method");
  auto held = std::make_shared<GilObject>(std::move(obj));
  return [held, name](const PlannerSpec&, std::uint64_t seed) -> std::unique_ptr<Planner> {
    py::gil_scoped_acquire gil;
    try {
      if (py::hasattr(held->obj, "reset")) held->obj.attr("reset")(seed);
    } catch (py::error_already_set& e) {
      const std::string text = python_error_text(e);
      keep_planner_exception(e);
      throw PlannerError("planner '" + name + "': reset(" + std::to_string(seed) + ") raised: " + text);
    }
    return std::make_unique<PyPlanner>(held, name);
  };
}

/// Planners named in Python: a built-in or registered name, or a Python object with solve().
/// Objects are registered for the duration (RegisteredForCall) under their `name` attribute.
class RegisteredForCall {
 public:
  ~RegisteredForCall() {
    for (const std::string& n : names_) unregister_planner(n);
  }
  std::string add(const py::object& p) {
    if (py::isinstance<py::str>(p)) return p.cast<std::string>();
    const std::string name = python_planner_name(p);
    if (is_registered_planner(name)) {
      throw py::value_error("planner name '" + name +
                            "' is registered already; give the object another `name` or pass the name");
    }
    try {
      register_planner(name, python_factory(p, name));
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
    names_.push_back(name);
    return name;
  }

 private:
  std::vector<std::string> names_;
};

// ---- The simulation ----------------------------------------------------------------------------
struct PySimulation {
  std::shared_ptr<const Model> model;
  std::unique_ptr<Simulation> sim;
  bool started = false;

  const Lattice& known() const {
    const SimState& s = sim->state();
    return model->spec.robot.sensor_range_m > 0.0 ? s.perceived : s.lattice;
  }

  void ensure_started() {
    if (!started) start();
  }
  void start() {
    if (started) throw std::runtime_error("the simulation has started already");
    started = true;
    guarded([this] { sim->start(); });
  }
  bool step() {
    ensure_started();
    if (sim->done()) return false;
    bool more = false;
    guarded([&] { more = sim->step(); });
    return more;
  }

  /// Runs `f` with the GIL released; a planner failure ends the run (outcome planner_error) and the
  /// Python exception that caused it is raised.
  template <class F>
  void guarded(F&& f) {
    forget_planner_exception();
    {
      py::gil_scoped_release release;
      try {
        f();
      } catch (const PlannerError& e) {  // from start()/step(); run() ends the run itself
        sim->fail(e.what());
      }
    }
    if (sim->state().outcome == Outcome::PlannerError) {
      raise_planner_exception();
      throw PlannerError(sim->state().error);
    }
  }
};

std::shared_ptr<const Model> as_model(const py::object& o) {
  if (py::isinstance<Model>(o)) return o.cast<std::shared_ptr<Model>>();
  if (py::isinstance<ScenarioSpec>(o)) return std::make_shared<const Model>(compile(o.cast<ScenarioSpec>()));
  if (py::isinstance<py::str>(o)) return std::make_shared<const Model>(compile(load_scenario_file_with_planners(o.cast<std::string>(), {})));
  throw py::type_error("expected a Model, a ScenarioSpec or a scenario file name");
}

std::unique_ptr<PySimulation> make_simulation(const py::object& scenario, const py::object& planner) {
  auto ps = std::make_unique<PySimulation>();
  ps->model = as_model(scenario);
  std::string name = ps->model->spec.planner.algorithm;
  // A Python object is registered only while its planner is made (make_planner wraps it in the
  // checking adapter every registered planner gets), so one object can serve many simulations.
  RegisteredForCall registered;
  if (py::isinstance<py::str>(planner)) {
    name = planner.cast<std::string>();
  } else if (!planner.is_none()) {
    name = registered.add(planner);
  }
  if (name != ps->model->spec.planner.algorithm) {
    // As --planner does: the spec names the planner, so the simulation's termination (the clonal
    // planners' generation cap and budget) and summary.json follow the planner actually used.
    auto copy = std::make_shared<Model>(*ps->model);
    copy->spec.planner.algorithm = name;
    ps->model = std::move(copy);
  }
  const Model& m = *ps->model;
  std::unique_ptr<Planner> p;
  forget_planner_exception();
  try {
    py::gil_scoped_release release;  // a registered Python planner's factory takes it back
    p = make_planner(name, m.spec.planner, m.spec.seed);
  } catch (const PlannerError&) {  // its reset(seed) raised
    raise_planner_exception();
    throw;
  }
  if (!p) throw py::value_error("unknown planner '" + name + "'");
  ps->sim = std::make_unique<Simulation>(*ps->model, std::move(p));
  return ps;
}

/// DangerInfo as Simulation::detect_danger() finds it now: occupied cells of the remaining memory.
DangerInfo danger_now(const PySimulation& ps) {
  DangerInfo d;
  const SimState& s = ps.sim->state();
  const Lattice& lat = ps.known();
  for (std::size_t i = s.path_index + 1; i < s.memory.size(); ++i) {
    if (lat.occupied(s.memory[i])) {
      d.points.push_back(s.memory[i]);
      d.path_indices.push_back(static_cast<int>(i - s.path_index));
    }
  }
  d.radius = ps.model->spec.planner.dmia.danger_radius;
  return d;
}

Path remaining_memory(const SimState& s) {
  if (s.memory.empty()) return {};
  return Path(s.memory.begin() + static_cast<std::ptrdiff_t>(s.path_index), s.memory.end());
}

FramesMode parse_frames(const std::string& f) {
  if (f == "none") return FramesMode::None;
  if (f == "events") return FramesMode::Events;
  if (f == "every") return FramesMode::Every;
  throw py::value_error("frames '" + f + "': use none, events or every");
}

#ifdef DMIASIM_HAVE_RENDER
FrameSize frame_size_for(const Model& m, std::optional<int> width_px) {
  OutputSpec out = m.spec.output;
  if (width_px) {
    if (*width_px < 16 || *width_px > 16384) throw py::value_error("width_px must be 16 to 16384");
    out.frame_width_px = *width_px;
    out.pixels_per_cell = 0;
  }
  return frame_size(m, out);
}

/// An off-screen renderer for one model, reused across frames.
class PyRenderer {
 public:
  PyRenderer(std::shared_ptr<const Model> model, std::optional<int> width_px)
      : model_(std::move(model)), size_(frame_size_for(*model_, width_px)) {
    BackendOptions o;
    o.antialias = kDefaultAntiAlias;
    backend_ = make_osmesa_backend(o);
  }
  py::array render(PySimulation& ps, std::optional<int> event) {
    draw(ps, event);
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
  void write_png(PySimulation& ps, const std::string& path, std::optional<int> event) {
    const Snapshot snap = snapshot(ps, event);
    if (!writer_) writer_ = make_frame_renderer(*model_, size_);
    py::gil_scoped_release release;
    writer_->write_png(snap, path);
  }
  int width_px() const { return size_.width_px; }
  int height_px() const { return size_.height_px; }

 private:
  Snapshot snapshot(PySimulation& ps, std::optional<int> event) const {
    if (ps.model.get() != model_.get()) throw py::value_error("this Renderer was made for another model");
    const PlanEvent* ev = nullptr;
    if (event) {
      const auto& evs = ps.sim->events();
      if (*event < 0 || static_cast<std::size_t>(*event) >= evs.size()) throw py::index_error("no such planning event");
      ev = &evs[static_cast<std::size_t>(*event)];
    }
    return ps.sim->snapshot(ev);
  }
  void draw(PySimulation& ps, std::optional<int> event) {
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
#endif

// ---- Errors --------------------------------------------------------------------------------------
py::exception<InputError>* g_input_error = nullptr;  // leaked: alive until the process ends
py::exception<PlannerError>* g_planner_error = nullptr;
py::exception<OutputError>* g_output_error = nullptr;
#ifdef DMIASIM_HAVE_RENDER
py::exception<RenderError>* g_render_error = nullptr;
#endif

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const InputError& e) {
    py::object inst = py::handle(g_input_error->ptr())(e.what());  // an instance, to carry the parts
    inst.attr("file") = e.loc().file;
    inst.attr("line") = e.loc().line;
    inst.attr("column") = e.loc().col;
    inst.attr("key") = e.key_path();
    inst.attr("message") = e.problem();
    inst.attr("fix") = e.fix();
    PyErr_SetObject(g_input_error->ptr(), inst.ptr());
  } catch (const PlannerError& e) {
    PyErr_SetString(g_planner_error->ptr(), e.what());
  } catch (const OutputError& e) {
    PyErr_SetString(g_output_error->ptr(), e.what());
#ifdef DMIASIM_HAVE_RENDER
  } catch (const RenderError& e) {
    PyErr_SetString(g_render_error->ptr(), e.what());
#endif
  }
}

}  // namespace
}  // namespace dmiasim

using namespace dmiasim;

PYBIND11_MODULE(_dmiasim, m) {
  m.doc() = "dmiasim: DMIA-PP path planning in a simulated dynamic world (the C++ library's Python binding)";
  m.attr("__version__") = DMIASIM_VERSION;
#ifdef DMIASIM_HAVE_RENDER
  m.attr("HAVE_RENDER") = true;
#else
  m.attr("HAVE_RENDER") = false;
#endif

  g_input_error = new py::exception<InputError>(m, "InputError", PyExc_ValueError);
  g_input_error->doc() = "Bad scenario input: file, line, column (1-based; 0 unknown), key, message, fix";
  g_planner_error = new py::exception<PlannerError>(m, "PlannerError", PyExc_RuntimeError);
  g_output_error = new py::exception<OutputError>(m, "OutputError", PyExc_OSError);
#ifdef DMIASIM_HAVE_RENDER
  g_render_error = new py::exception<RenderError>(m, "RenderError", PyExc_RuntimeError);
#endif
  py::register_exception_translator(&translate);

  // ---- scenarios -------------------------------------------------------------------------------
  py::class_<ScenarioSpec>(m, "ScenarioSpec", "A loaded and validated scenario (scenario/spec.h)")
      .def_readonly("name", &ScenarioSpec::name)
      .def_readonly("description", &ScenarioSpec::description)
      .def_readonly("seed", &ScenarioSpec::seed)
      .def_readonly("dt_s", &ScenarioSpec::dt_s)
      .def_readonly("max_steps", &ScenarioSpec::max_steps)
      .def_readonly("cell_m", &ScenarioSpec::cell_m)
      .def_readonly("source_file", &ScenarioSpec::source_file)
      .def_readonly("cost", &ScenarioSpec::cost)
      .def_property_readonly("planner", [](const ScenarioSpec& s) { return s.planner.algorithm; })
      .def_property_readonly("danger_radius", [](const ScenarioSpec& s) { return s.planner.dmia.danger_radius; })
      .def_property_readonly("start", [](const ScenarioSpec& s) { return s.robot.start; })
      .def_property_readonly("goal", [](const ScenarioSpec& s) { return s.robot.goal; })
      .def("to_dict", [](const ScenarioSpec& s) { return json_to_py(spec_to_json(s)); },
           "The effective scenario (spec_to_json): every key with defaults filled in")
      .def("__repr__", [](const ScenarioSpec& s) { return "<ScenarioSpec " + s.name + ">"; });

  m.def("load_scenario_file",
        [](const std::string& path, const py::object& overrides) {
          return load_scenario_file_with_planners(path, to_overrides(overrides));
        },
        py::arg("path"), py::arg("overrides") = py::none(),
        "Loads and validates a scenario file. overrides: {key.path: value} or ['key.path=value', ...], "
        "applied before validation exactly like --set. Raises InputError.");
  m.def("load_scenario_text",
        [](const std::string& yaml, const std::string& file_name, const std::string& base_dir,
           const py::object& overrides) {
          return load_scenario_text_with_planners(yaml, file_name, base_dir, to_overrides(overrides));
        },
        py::arg("yaml"), py::arg("file_name") = "<text>", py::arg("base_dir") = ".",
        py::arg("overrides") = py::none(), "The same from YAML text; file_name is used in messages.");

  py::class_<Model, std::shared_ptr<Model>>(m, "Model", "compile(spec): the immutable model a simulation runs")
      .def_readonly("spec", &Model::spec)
      .def_readonly("width", &Model::width)
      .def_readonly("height", &Model::height)
      .def_readonly("cell_m", &Model::cell_m)
      .def_property_readonly("static_blocked", [](py::object self) {
        const Model& md = self.cast<const Model&>();
        return byte_view(md.static_blocked, md.width, md.height, self);
      });
  m.def("compile", [](const ScenarioSpec& s) { return std::make_shared<Model>(compile(s)); }, py::arg("spec"),
        "Resolves defaults and builds the model. Raises InputError.");

  // ---- cost --------------------------------------------------------------------------------------
  py::class_<CostModel>(m, "CostModel", "F's connectivity, metric and weights (cost/cost.h)")
      .def(py::init([](int connectivity, const std::string& metric, double w_distance, double w_turn, double w_clearance) {
             CostModel c;
             if (connectivity != 4 && connectivity != 8) throw py::value_error("connectivity must be 4 or 8");
             c.connectivity = connectivity == 4 ? Connectivity::Four : Connectivity::Eight;
             if (metric != "unit" && metric != "octile") throw py::value_error("metric must be unit or octile");
             c.metric = metric == "unit" ? Metric::Unit : Metric::Octile;
             c.weights = {w_distance, w_turn, w_clearance};
             return c;
           }),
           py::arg("connectivity") = 8, py::arg("metric") = "unit", py::arg("w_distance") = 1.0,
           py::arg("w_turn") = 1.0, py::arg("w_clearance") = 1.0)
      .def_property_readonly("connectivity", [](const CostModel& c) { return static_cast<int>(c.connectivity); })
      .def_property_readonly("metric", [](const CostModel& c) { return c.metric == Metric::Unit ? "unit" : "octile"; })
      .def_property_readonly("w_distance", [](const CostModel& c) { return c.weights.distance; })
      .def_property_readonly("w_turn", [](const CostModel& c) { return c.weights.turn; })
      .def_property_readonly("w_clearance", [](const CostModel& c) { return c.weights.clearance; });

  py::class_<CostBreakdown>(m, "CostBreakdown", "F(P) and its parts (paper eq. 2-3)")
      .def_readonly("distance", &CostBreakdown::distance)
      .def_readonly("turns", &CostBreakdown::turns)
      .def_readonly("clearance", &CostBreakdown::clearance)
      .def_readonly("total", &CostBreakdown::total, "F")
      .def_property_readonly("F", [](const CostBreakdown& c) { return c.total; })
      .def("__repr__", [](const CostBreakdown& c) {
        std::ostringstream s;
        s << "CostBreakdown(F=" << c.total << ", distance=" << c.distance << ", turns=" << c.turns
          << ", clearance=" << c.clearance << ")";
        return s.str();
      });

  // ---- requests and results ----------------------------------------------------------------------
  py::class_<DangerInfo>(m, "DangerInfo", "Definition 3: the danger points and the danger radius R")
      .def_readonly("points", &DangerInfo::points)
      .def_readonly("path_indices", &DangerInfo::path_indices)
      .def_readonly("radius", &DangerInfo::radius, "R in cells");
  py::class_<Termination>(m, "Termination")
      .def_readonly("budget_ms", &Termination::budget_ms)
      .def_readonly("max_iterations", &Termination::max_iterations)
      .def_readonly("max_evaluations", &Termination::max_evaluations);

  py::class_<PyRequest, std::shared_ptr<PyRequest>>(m, "PlanRequest",
                                                    "What a planner is asked at a planning event (planner/planner.h)")
      .def(py::init([](const py::array& occupancy, Cell start, Cell goal, const CostModel& cost, const py::object& memory,
                       const std::vector<Cell>& danger_points, int danger_radius, double cell_m) {
             Path mem = memory.is_none() ? Path{} : memory.cast<Path>();
             DangerInfo d;
             d.points = danger_points;
             d.radius = danger_radius;
             for (Cell c : d.points) {
               const auto it = std::find(mem.begin(), mem.end(), c);
               d.path_indices.push_back(it == mem.end() ? -1 : static_cast<int>(it - mem.begin()));
             }
             Lattice lat = lattice_from_array(occupancy, cell_m);
             if (!lat.inside(start) || !lat.inside(goal)) throw py::value_error("start and goal must lie on the lattice");
             return PyRequest::owned(std::move(lat), cost, start, goal, std::move(mem), std::move(d), Termination{}, -1);
           }),
           py::arg("occupancy"), py::arg("start"), py::arg("goal"), py::arg("cost") = CostModel{},
           py::arg("memory") = py::none(), py::arg("danger_points") = std::vector<Cell>{},
           py::arg("danger_radius") = 4, py::arg("cell_m") = 1.0,
           "A request on a lattice given as a (height, width) array, row 0 the bottom row, non-zero = occupied.")
      .def_property_readonly("start", [](const PyRequest& r) { return r.get().start; })
      .def_property_readonly("goal", [](const PyRequest& r) { return r.get().goal; })
      .def_property_readonly("step", [](const PyRequest& r) { return r.get().step; })
      .def_property_readonly("width", [](const PyRequest& r) { return r.get().lattice->width(); })
      .def_property_readonly("height", [](const PyRequest& r) { return r.get().lattice->height(); })
      .def_property_readonly("memory", [](const PyRequest& r) { const auto* p = r.get().memory; return p ? *p : Path{}; },
                             "The current memory cell P^M from the start to the goal (empty at the first plan)")
      .def_property_readonly("danger", [](const PyRequest& r) { return r.get().danger; })
      .def_property_readonly("termination", [](const PyRequest& r) { return r.get().termination; })
      .def_property_readonly("cost", [](const PyRequest& r) { return *r.get().cost; })
      .def_property_readonly("occupancy", [](const PyRequest& r) {
        const Lattice& l = *r.get().lattice;
        return byte_copy(l.occupancy(), l.width(), l.height());
      }, "A copy of the occupancy, shape (height, width), row 0 the bottom row")
      .def("occupied", [](const PyRequest& r, Cell c) { return r.get().lattice->occupied(c); })
      .def("free", [](const PyRequest& r, Cell c) { return r.get().lattice->free(c); })
      .def("move_allowed", [](const PyRequest& r, Cell a, Cell b) { return move_allowed(*r.get().cost, *r.get().lattice, a, b); },
           "The single move a->b: adjacency per connectivity, b free, no corner cut")
      .def("evaluate", [](const PyRequest& r, const Path& p) { return evaluate(*r.get().cost, *r.get().lattice, p); },
           py::arg("path"), "F(P) and its breakdown on this request's lattice")
      .def("check", [](const PyRequest& r, const Path& p) { return check_text(check_path(*r.get().cost, *r.get().lattice, p)); },
           py::arg("path"), "'ok' or why the path is not valid (cost/cost.h check_path)")
      .def("copy", &PyRequest::copy, "An owned copy that stays valid after the planning event");

  py::class_<PlanResult>(m, "PlanResult", "A planner's answer (planner/planner.h)")
      .def(py::init([](const py::object& path, const std::string& status, long iterations, int generations, long evaluations) {
             PlanResult r;
             if (!path.is_none()) r.path = path.cast<Path>();
             r.status = parse_status(status);
             r.iterations = iterations;
             r.generations = generations;
             r.evaluations = evaluations;
             return r;
           }),
           py::arg("path") = py::none(), py::arg("status") = "approximate", py::arg("iterations") = 0,
           py::arg("generations") = 0, py::arg("evaluations") = 0)
      .def_property_readonly("status", [](const PlanResult& r) { return std::string(to_string(r.status)); })
      .def_property_readonly("has_path", [](const PlanResult& r) { return has_path(r.status); })
      .def_readonly("path", &PlanResult::path)
      .def_readonly("cost", &PlanResult::cost)
      .def_readonly("iterations", &PlanResult::iterations)
      .def_readonly("generations", &PlanResult::generations)
      .def_readonly("radius_used", &PlanResult::radius_used)
      .def_readonly("evaluations", &PlanResult::evaluations)
      .def_readonly("global_fallback", &PlanResult::global_fallback)
      .def_readonly("best_f_per_generation", &PlanResult::best_f_per_generation)
      .def_readonly("wall_ms", &PlanResult::wall_ms)
      .def("__repr__", [](const PlanResult& r) {
        std::ostringstream s;
        s << "PlanResult(" << to_string(r.status) << ", " << r.path.size() << " cells, F=" << r.cost.total << ")";
        return s.str();
      });

  // ---- planners ----------------------------------------------------------------------------------
  py::class_<Planner>(m, "Planner", "A planner made by make_planner(): astar, dstar-lite, dmia, ais or a registered one")
      .def_property_readonly("name", [](const Planner& p) { return std::string(p.name()); })
      .def("solve",
           [](Planner& p, const PyRequest& r) {
             const PlanRequest& q = r.get();
             py::gil_scoped_release release;
             const Stopwatch watch;
             PlanResult res = p.solve(q);
             res.wall_ms = watch.elapsed_ms();
             return res;
           },
           py::arg("request"), "Plans for the request (GIL released)")
      .def("reset", &Planner::reset, "Forget incremental state");
  m.def("planner_names", &planner_names, "Built-in and registered planner names");
  m.def("parse_seeds", &parse_seeds, py::arg("text"), "'1-20', '1,3,5' or mixes, as --seeds takes them");
  m.def("make_planner",
        [](const std::string& name, const py::object& scenario, std::optional<std::uint64_t> seed) {
          PlannerSpec spec;
          std::uint64_t s = seed.value_or(1);
          if (!scenario.is_none()) {
            const ScenarioSpec& ss = py::isinstance<Model>(scenario) ? scenario.cast<const Model&>().spec
                                                                     : scenario.cast<const ScenarioSpec&>();
            spec = ss.planner;
            if (!seed) s = ss.seed;
          }
          std::unique_ptr<Planner> p;
          forget_planner_exception();
          try {
            py::gil_scoped_release release;  // a registered Python planner's factory takes it back
            p = make_planner(name, spec, s);
          } catch (const PlannerError&) {  // its reset(seed) raised
            raise_planner_exception();
            throw;
          }
          if (!p) throw py::value_error("unknown planner '" + name + "'");
          return p;
        },
        py::arg("name"), py::arg("scenario") = py::none(), py::arg("seed") = py::none(),
        "A planner configured from a scenario's (or a Model's) planner section; seed: its stream's seed "
        "(default the scenario's)");
  m.def("plan_exact", [](const PyRequest& r) {
          const PlanRequest& q = r.get();
          py::gil_scoped_release release;
          return plan_exact(*q.lattice, *q.cost, q.start, q.goal);
        }, py::arg("request"), "The optimum F* (A*) for the request");
  m.def("evaluate",
        [](const CostModel& cost, const py::object& lattice, const Path& path) {
          if (py::isinstance<PyRequest>(lattice)) return evaluate(cost, *lattice.cast<const PyRequest&>().get().lattice, path);
          return evaluate(cost, lattice_from_array(lattice.cast<py::array>(), 1.0), path);
        },
        py::arg("cost"), py::arg("lattice"), py::arg("path"),
        "F(P) of any path on a lattice (a PlanRequest or a (height, width) occupancy array)");
  m.def("check_path",
        [](const CostModel& cost, const py::object& lattice, const Path& path) {
          if (py::isinstance<PyRequest>(lattice)) return check_text(check_path(cost, *lattice.cast<const PyRequest&>().get().lattice, path));
          return check_text(check_path(cost, lattice_from_array(lattice.cast<py::array>(), 1.0), path));
        },
        py::arg("cost"), py::arg("lattice"), py::arg("path"));
  m.def("register_planner",
        [](const std::string& name, const py::object& planner) {
          try {
            register_planner(name, python_factory(planner, name));
          } catch (const std::invalid_argument& e) {
            throw py::value_error(e.what());
          }
        },
        py::arg("name"), py::arg("planner"),
        "Registers a Python planner (an object with solve(request), optionally reset(seed)) under a name for "
        "Simulation, make_planner and compare, until unregister_planner(name) or the interpreter exits");
  m.def("unregister_planner", &unregister_planner, py::arg("name"));
  m.def("_unregister_python_planners", [] {
    // atexit: the registry must not outlive the interpreter holding Python objects.
    for (const std::string& n : planner_names()) unregister_planner(n);
    forget_planner_exception();
  });

  // ---- the simulation ----------------------------------------------------------------------------
  py::class_<PlanEvent>(m, "PlanEvent", "One planning event (a line of events.jsonl)")
      .def_readonly("index", &PlanEvent::index)
      .def_readonly("step", &PlanEvent::step)
      .def_readonly("time_s", &PlanEvent::time_s)
      .def_property_readonly("trigger", [](const PlanEvent& e) { return std::string(to_string(e.trigger)); })
      .def_readonly("danger", &PlanEvent::danger)
      .def_readonly("planner", &PlanEvent::planner)
      .def_readonly("start", &PlanEvent::start)
      .def_readonly("old_path", &PlanEvent::old_path)
      .def_readonly("result", &PlanEvent::result);

  py::class_<PySimulation>(m, "Simulation",
                           "The fixed-step loop (sim/simulation.h). planner: None (the scenario's), a name, or a "
                           "Python object with solve(request)")
      .def(py::init(&make_simulation), py::arg("scenario"), py::arg("planner") = py::none())
      .def("start", &PySimulation::start, "Step 0: the initial plan (also done by the first step())")
      .def("step", &PySimulation::step, "Advances one step; False once the run is over")
      .def("run",
           [](PySimulation& ps, const py::object& out, bool force, const std::string& frames, bool dump_lattice,
              std::optional<int> width_px) {
             if (ps.started) throw std::runtime_error("run() runs a fresh simulation: it has started already");
             if (out.is_none()) {
               ps.started = true;
               ps.guarded([&] { ps.sim->run(); });
               return json_to_py(summary_json(*ps.sim, DMIASIM_VERSION));
             }
             OutputOptions oo;
             oo.dir = py::str(out).cast<std::string>();
             oo.force = force;
             oo.frames = parse_frames(frames);
             oo.dump_lattice = dump_lattice;
             oo.version = DMIASIM_VERSION;
#ifdef DMIASIM_HAVE_RENDER
             std::unique_ptr<FrameRenderer> renderer;
             if (oo.frames != FramesMode::None) {
               renderer = make_frame_renderer(*ps.model, frame_size_for(*ps.model, width_px));
               oo.frame_writer = [&renderer](const Snapshot& s, const std::string& p) { renderer->write_png(s, p); };
             }
#else
             (void)width_px;
             if (oo.frames != FramesMode::None) throw py::value_error("frames need the renderer, which this build lacks");
#endif
             ps.started = true;
             nlohmann::json summary;
             ps.guarded([&] { summary = run_and_write(*ps.sim, oo); });
             return json_to_py(summary);
           },
           py::arg("out") = py::none(), py::arg("force") = false, py::arg("frames") = "none",
           py::arg("dump_lattice") = false, py::arg("width_px") = py::none(),
           "Runs to the end (GIL released) and returns the summary (summary.json's object). With out, writes "
           "the run's outputs there as `dmiasim run` does. A Python planner's exception ends the run with "
           "outcome planner_error, the outputs so far written, and is raised again.")
      .def_property_readonly("done", [](const PySimulation& ps) { return ps.sim->done(); })
      .def_property_readonly("outcome", [](const PySimulation& ps) { return std::string(to_string(ps.sim->state().outcome)); })
      .def_property_readonly("error", [](const PySimulation& ps) { return ps.sim->state().error; })
      .def_property_readonly("step_index", [](const PySimulation& ps) { return ps.sim->state().step; }, "The last step done")
      .def_property_readonly("time_s", [](const PySimulation& ps) { return ps.sim->state().time_s; })
      .def_property_readonly("model", [](const PySimulation& ps) { return std::const_pointer_cast<Model>(ps.model); })
      .def_property_readonly("planner_name", [](const PySimulation& ps) { return std::string(ps.sim->planner().name()); })
      .def_property_readonly("lattice", [](py::object self) {
        const PySimulation& ps = self.cast<const PySimulation&>();
        const Lattice& l = ps.sim->state().lattice;
        return byte_view(l.occupancy(), l.width(), l.height(), self);
      }, "The true occupancy, a read-only view without copy (shape (height, width), row 0 the bottom row), live "
         "as the simulation steps; it keeps the simulation alive")
      .def_property_readonly("known_lattice", [](py::object self) {
        const PySimulation& ps = self.cast<const PySimulation&>();
        const Lattice& l = ps.known();
        return byte_view(l.occupancy(), l.width(), l.height(), self);
      }, "What the robot knows (the perceived lattice with robot.sensor_range_m > 0), a view like lattice")
      .def_property_readonly("robot", [](const PySimulation& ps) {
        const SimState& s = ps.sim->state();
        const RobotSpec& r = ps.model->spec.robot;
        py::dict d;
        d["position_m"] = vec_tuple(s.robot_m);
        d["cell"] = s.robot_cell;
        d["radius_m"] = r.radius_m;
        d["speed_mps"] = r.speed_mps;
        d["start"] = r.start;
        d["goal"] = r.goal;
        d["cells_entered"] = s.cells_entered;  // the executed cells are streamed, not kept
        d["waiting"] = std::string(to_string(s.waiting));
        d["wait_steps"] = s.wait_steps;
        d["executed"] = s.executed;
        return d;
      }, "The robot: position_m, cell, radius_m, speed_mps, start, goal, cells_entered (count), waiting, wait_steps, executed F")
      .def_property_readonly("bodies", [](const PySimulation& ps) {
        const Snapshot snap = ps.sim->snapshot();
        const SimState& s = ps.sim->state();
        py::list out;
        for (std::size_t i = 0; i < snap.bodies.size(); ++i) {
          const BodySnapshot& b = snap.bodies[i];
          py::dict d;
          d["id"] = b.id;
          static const char* kinds[] = {"static", "velocity", "waypoints", "dynamic", "crawler"};
          d["motion"] = kinds[static_cast<int>(b.motion)];
          d["fixed"] = b.fixed;
          d["present"] = b.present;
          std::vector<Cell> cells;
          if (i < s.body_cells.size()) {
            for (int c : s.body_cells[i]) cells.push_back(s.lattice.cell(c));
          }
          d["cells"] = cells;
          py::list polys;
          for (const auto& poly : b.outline.polygons_m) {
            py::list pl;
            for (const Vec2& v : poly) pl.append(vec_tuple(v));
            polys.append(pl);
          }
          d["polygons_m"] = polys;
          py::list circles;
          for (std::size_t k = 0; k < b.outline.circle_centres_m.size(); ++k) {
            circles.append(py::make_tuple(vec_tuple(b.outline.circle_centres_m[k]), b.outline.circle_radii_m[k]));
          }
          d["circles_m"] = circles;
          out.append(d);
        }
        return out;
      }, "Every obstacle: id, motion, fixed, present, the lattice cells it overlaps, its outline")
      .def_property_readonly("memory", [](const PySimulation& ps) { return remaining_memory(ps.sim->state()); },
                             "The memory cell P^M from the robot's current cell to the goal")
      .def_property_readonly("danger", [](const PySimulation& ps) { return danger_now(ps); },
                             "The danger points on the memory cell now (Definitions 2-3) and R")
      .def_property_readonly("danger_radius", [](const PySimulation& ps) { return ps.model->spec.planner.dmia.danger_radius; },
                             "R in cells (planner.dmia.danger_radius)")
      .def_property_readonly("events", [](const PySimulation& ps) { return ps.sim->events(); })
      .def_property_readonly("collisions", [](const PySimulation& ps) {
        py::list out;
        for (const Collision& c : ps.sim->state().collisions) out.append(py::make_tuple(c.step, c.id));
        return out;
      }, "(step, obstacle id) of every collision")
      .def_property_readonly("replans", [](const PySimulation& ps) { return ps.sim->state().replans; })
      .def_property_readonly("danger_signals", [](const PySimulation& ps) { return ps.sim->state().danger_signals; })
      .def_property_readonly("executed", [](const PySimulation& ps) { return ps.sim->state().executed; })
      .def("request", [](const PySimulation& ps) {
        const SimState& s = ps.sim->state();
        return PyRequest::owned(ps.known(), ps.model->spec.cost, s.robot_cell, ps.model->spec.robot.goal,
                                remaining_memory(s), danger_now(ps), Termination{}, s.step);
      }, "An owned PlanRequest for this moment, as the simulation would ask its planner")
      .def("evaluate", [](const PySimulation& ps, const Path& p) { return evaluate(ps.model->spec.cost, ps.known(), p); },
           py::arg("path"), "F(P) on the lattice the robot knows now")
      .def("summary", [](const PySimulation& ps) { return json_to_py(summary_json(*ps.sim, DMIASIM_VERSION)); });

  // ---- compare -----------------------------------------------------------------------------------
  py::class_<CompareRow>(m, "CompareRow", "One Table 1 row (sim/compare.h)")
      .def_readonly("planner", &CompareRow::planner)
      .def_readonly("runs", &CompareRow::runs)
      .def_readonly("reached", &CompareRow::reached)
      .def_readonly("distance", &CompareRow::distance)
      .def_readonly("turns", &CompareRow::turns)
      .def_readonly("clearance", &CompareRow::clearance)
      .def_readonly("f", &CompareRow::f)
      .def_readonly("success", &CompareRow::success)
      .def_readonly("collisions", &CompareRow::collisions)
      .def_readonly("replans", &CompareRow::replans)
      .def_readonly("events", &CompareRow::events)
      .def_readonly("median_ms", &CompareRow::median_ms)
      .def_readonly("p95_ms", &CompareRow::p95_ms)
      .def_readonly("ratio_events", &CompareRow::ratio_events)
      .def_readonly("events_without_path", &CompareRow::events_without_path)
      .def_readonly("global_fallbacks", &CompareRow::global_fallbacks)
      .def_readonly("ratio_mean", &CompareRow::ratio_mean)
      .def_readonly("ratio_median", &CompareRow::ratio_median);
  py::class_<CompareResult>(m, "CompareResult")
      .def_readonly("scenario_name", &CompareResult::scenario_name)
      .def_readonly("rows", &CompareResult::rows)
      .def("row", [](const CompareResult& r, const std::string& planner) {
        for (const CompareRow& row : r.rows) {
          if (row.planner == planner) return row;
        }
        throw py::key_error(planner);
      })
      .def("table", &compare_table, "The fixed-width table dmiasim compare prints")
      .def("markdown", &compare_markdown)
      .def("csv", &compare_csv)
      .def("to_dict", [](const CompareResult& r) { return json_to_py(compare_json(r)); }, "compare.json's object")
      .def("write", [](const CompareResult& r, const std::string& dir, bool force) { write_compare(r, dir, force); },
           py::arg("dir"), py::arg("force") = false, "compare.json, compare.csv and compare.md into dir")
      .def("__str__", &compare_table);

  m.def("compare",
        [](const std::string& scenario, const py::list& planners, const py::object& seeds, const py::object& sets,
           bool equal_time, const py::object& progress) {
          RegisteredForCall registered;
          CompareOptions o;
          o.scenario = scenario;
          for (const py::handle p : planners) o.planners.push_back(registered.add(py::reinterpret_borrow<py::object>(p)));
          std::set<std::string> seen;
          for (const auto& n : o.planners) {
            if (!seen.insert(n).second) throw py::value_error("planner '" + n + "' is given twice");
          }
          if (py::isinstance<py::str>(seeds)) {
            o.seeds = parse_seeds(seeds.cast<std::string>());
          } else {
            for (const py::handle s : seeds) o.seeds.push_back(s.cast<std::uint64_t>());
          }
          o.equal_time = equal_time;
          o.sets = to_overrides(sets);
          struct Stop {};
          o.progress = [&progress](std::size_t done, std::size_t total) {
            if (t_planner_exception) throw Stop{};  // a Python planner raised: stop after its run
            py::gil_scoped_acquire gil;
            if (PyErr_CheckSignals() != 0) {  // Ctrl-C between runs
              py::error_already_set e;
              keep_planner_exception(e);
              throw Stop{};
            }
            if (!progress.is_none()) {
              try {
                progress(done, total);
              } catch (py::error_already_set& e) {
                keep_planner_exception(e);
                throw Stop{};
              }
            }
          };
          forget_planner_exception();
          CompareResult res;
          try {
            py::gil_scoped_release release;
            res = run_compare(o);
          } catch (const Stop&) {
            raise_planner_exception();
            throw;
          } catch (const PlannerError&) {
            raise_planner_exception();
            throw;
          }
          res.options.progress = nullptr;  // it refers to this call's arguments
          return res;
        },
        py::arg("scenario"), py::arg("planners") = py::make_tuple("dmia", "ais", "astar", "dstar-lite"),
        py::arg("seeds") = py::none(), py::arg("sets") = py::none(), py::arg("equal_time") = false,
        py::arg("progress") = py::none(),
        "Every planner on every seed, closed loop, on identical obstacle motion (dmiasim compare). planners: names "
        "and Python planner objects (named by their `name` attribute). seeds: an iterable of ints or '1-20'. "
        "sets: overrides for every run. progress(done, total) is called after every run.");

#ifdef DMIASIM_HAVE_RENDER
  py::class_<PyRenderer>(m, "Renderer", "The off-screen frame renderer (OSMesa) for one simulation's model")
      .def(py::init([](const PySimulation& ps, std::optional<int> width_px) {
             return std::make_unique<PyRenderer>(ps.model, width_px);
           }),
           py::arg("simulation"), py::arg("width_px") = py::none(),
           "width_px: frame width (default the scenario's output.frame_width_px or pixels_per_cell)")
      .def("render", &PyRenderer::render, py::arg("simulation"), py::arg("event") = py::none(),
           "The frame as a (height, width, 3) uint8 array, top row first; event: an index into "
           "simulation.events to draw that event's danger points and old path")
      .def("write_png", &PyRenderer::write_png, py::arg("simulation"), py::arg("path"), py::arg("event") = py::none())
      .def_property_readonly("width_px", &PyRenderer::width_px)
      .def_property_readonly("height_px", &PyRenderer::height_px);
#endif
}

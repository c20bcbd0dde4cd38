// Argument conversion, held Python objects, the planner's kept exception and the Ctrl-C scope
// (binding.h).
#include <cmath>
#include <cstring>
#include <limits>

#include "binding.h"
#include "core/interrupt.h"

namespace {
bool index_value(PyObject* o, long long& v) {
  PyObject* i = PyNumber_Index(o);
  if (i == nullptr) {
    PyErr_Clear();
    return false;
  }
  int overflow = 0;
  v = PyLong_AsLongLongAndOverflow(i, &overflow);
  Py_DECREF(i);
  if (overflow != 0 || (v == -1 && PyErr_Occurred() != nullptr)) {
    PyErr_Clear();
    return false;
  }
  return true;
}
}  // namespace

namespace pybind11::detail {
bool type_caster<dmiasim::Cell>::load(handle src, bool) {
  if (!src || PyUnicode_Check(src.ptr()) || !PySequence_Check(src.ptr())) return false;
  const auto seq = reinterpret_borrow<sequence>(src);
  if (seq.size() != 2) return false;
  const object x = seq[0], y = seq[1];
  if (PyBool_Check(x.ptr()) || PyBool_Check(y.ptr())) return false;
  if (!PyIndex_Check(x.ptr()) || !PyIndex_Check(y.ptr())) return false;  // ints, numpy ints
  long long xv = 0, yv = 0;
  if (!index_value(x.ptr(), xv) || !index_value(y.ptr(), yv)) return false;
  if (xv < std::numeric_limits<int>::min() || xv > std::numeric_limits<int>::max() ||
      yv < std::numeric_limits<int>::min() || yv > std::numeric_limits<int>::max()) {
    return false;
  }
  value.x = static_cast<int>(xv);
  value.y = static_cast<int>(yv);
  return true;
}
}  // namespace pybind11::detail

namespace dmiasim::py_binding {

std::string type_name(const py::handle& o) { return py::str(py::type::handle_of(o).attr("__name__")).cast<std::string>(); }

void bad_value(const std::string& arg, const std::string& rule) { throw py::value_error(arg + ": " + rule); }

void bad_type(const std::string& arg, const std::string& rule, const py::handle& got) {
  throw py::type_error(arg + ": " + rule + " (got " + type_name(got) + ")");
}

long long to_int(const py::handle& o, const std::string& arg, long long lo, long long hi) {
  if (PyBool_Check(o.ptr()) || !PyIndex_Check(o.ptr())) bad_type(arg, "expected an integer", o);
  const py::object idx = py::reinterpret_steal<py::object>(PyNumber_Index(o.ptr()));
  if (!idx) throw py::error_already_set();
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(idx.ptr(), &overflow);
  if (overflow != 0 || v < lo || v > hi) {
    bad_value(arg, std::string(py::str(o)) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  return v;
}

double to_number(const py::handle& o, const std::string& arg, double lo, double hi) {
  if (PyBool_Check(o.ptr()) || !(PyFloat_Check(o.ptr()) || PyIndex_Check(o.ptr()) || PyNumber_Check(o.ptr()))) {
    bad_type(arg, "expected a number", o);
  }
  const double v = PyFloat_AsDouble(o.ptr());
  if (v == -1.0 && PyErr_Occurred()) throw py::error_already_set();
  if (std::isnan(v)) bad_value(arg, "NaN is not a number; give a finite value from " + py::str(py::float_(lo)).cast<std::string>() + " to " + py::str(py::float_(hi)).cast<std::string>());
  if (!(v >= lo && v <= hi)) {
    bad_value(arg, py::str(py::float_(v)).cast<std::string>() + " is outside " + py::str(py::float_(lo)).cast<std::string>() +
                       " to " + py::str(py::float_(hi)).cast<std::string>() + " (finite)");
  }
  return v;
}

Cell to_cell(const py::handle& o, const std::string& arg) {
  py::detail::make_caster<Cell> caster;
  if (!caster.load(o, true)) bad_type(arg, "expected an (x, y) pair of integers that fit a 32-bit int", o);
  return py::detail::cast_op<Cell>(caster);
}

Path to_path(const py::handle& o, const std::string& arg) {
  Path out;
  if (py::isinstance<py::array>(o)) {
    const auto a = py::reinterpret_borrow<py::array>(o);
    const char kind = a.dtype().kind();
    if (kind != 'i' && kind != 'u') {
      bad_type(arg, "an array path must hold integers (dtype " + std::string(py::str(a.dtype())) + ")", o);
    }
    if (a.ndim() != 2 || a.shape(1) != 2) {
      if (!(a.ndim() == 1 && a.shape(0) == 0)) bad_value(arg, "an array path must have shape (N, 2)");
      return out;
    }
    const auto v = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(a);
    const long long* p = v.data();
    out.reserve(static_cast<std::size_t>(a.shape(0)));
    for (py::ssize_t i = 0; i < a.shape(0); ++i) {
      const long long x = p[2 * i], y = p[2 * i + 1];
      if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max() ||
          y < std::numeric_limits<int>::min() || y > std::numeric_limits<int>::max()) {
        bad_value(arg + "[" + std::to_string(i) + "]", "coordinates must fit a 32-bit int");
      }
      out.push_back(Cell{static_cast<int>(x), static_cast<int>(y)});
    }
    return out;
  }
  if (py::isinstance<py::str>(o) || !PySequence_Check(o.ptr())) {
    bad_type(arg, "expected a sequence of (x, y) cells or an (N, 2) integer array", o);
  }
  const auto seq = py::reinterpret_borrow<py::sequence>(o);
  out.reserve(seq.size());
  for (std::size_t i = 0; i < seq.size(); ++i) out.push_back(to_cell(seq[i], arg + "[" + std::to_string(i) + "]"));
  return out;
}

void check_inside(const Path& path, int width, int height, const std::string& arg) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Cell c = path[i];
    if (c.x < 0 || c.y < 0 || c.x >= width || c.y >= height) {
      bad_value(arg + "[" + std::to_string(i) + "]", "(" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                                                         ") lies outside the " + std::to_string(width) + "x" +
                                                         std::to_string(height) + " lattice (0 <= x < width, 0 <= y < height)");
    }
  }
}

Lattice lattice_from_array(const py::handle& occupancy, double cell_m, const std::string& arg) {
  py::array a;
  if (py::isinstance<py::array>(occupancy)) {
    a = py::reinterpret_borrow<py::array>(occupancy);
  } else {
    try {
      a = py::module_::import("numpy").attr("asarray")(occupancy);
    } catch (py::error_already_set&) {
      bad_type(arg, "expected a (height, width) array of occupancy values", occupancy);
    }
  }
  const char kind = a.dtype().kind();
  if (kind != 'b' && kind != 'i' && kind != 'u' && kind != 'f') {
    bad_type(arg, "occupancy values must be bool, integer or float (non-zero = occupied), not dtype " +
                      std::string(py::str(a.dtype())),
             occupancy);
  }
  if (a.ndim() != 2) bad_value(arg, "must be a 2-D array of shape (height, width), got " + std::to_string(a.ndim()) + " dimensions");
  const auto h = a.shape(0), w = a.shape(1);
  if (w <= 0 || h <= 0) bad_value(arg, "must not be empty (shape (height, width), both >= 1)");
  if (static_cast<long long>(w) * h > kMaxLatticeCells) {
    bad_value(arg, "has " + std::to_string(static_cast<long long>(w) * h) + " cells; at most " +
                       std::to_string(kMaxLatticeCells) + " are allowed");
  }
  Lattice lat(static_cast<int>(w), static_cast<int>(h), cell_m);
  const auto n = static_cast<std::size_t>(w * h);
  if (kind == 'f') {
    const auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    const double* p = v.data();
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isnan(p[i])) {
        const auto y = static_cast<long long>(i) / w, x = static_cast<long long>(i) % w;
        bad_value(arg, "entry [" + std::to_string(y) + ", " + std::to_string(x) +
                           "] is NaN; occupancy is non-zero = occupied, so every value must be a number");
      }
      if (p[i] != 0.0) lat.set_static(lat.cell(static_cast<int>(i)), true);
    }
  } else if (a.itemsize() == 1) {  // bool, int8, uint8: the bytes as they are
    const auto v = py::array_t<std::uint8_t, py::array::c_style>::ensure(a.attr("view")("uint8"));
    const auto c = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(v);
    const std::uint8_t* p = c.data();
    for (std::size_t i = 0; i < n; ++i) {
      if (p[i] != 0) lat.set_static(lat.cell(static_cast<int>(i)), true);
    }
  } else {
    // Wider integers: compared with zero in NumPy, so 256 or -256 stays occupied.
    const py::object nz = a.attr("__ne__")(0);
    const auto c = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(nz.attr("view")("uint8"));
    const std::uint8_t* p = c.data();
    for (std::size_t i = 0; i < n; ++i) {
      if (p[i] != 0) lat.set_static(lat.cell(static_cast<int>(i)), true);
    }
  }
  return lat;
}

py::array byte_view(const std::uint8_t* data, int width, int height, py::handle owner) {
  py::array a(py::dtype::of<std::uint8_t>(), {height, width}, {width, 1}, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array byte_copy(const std::vector<std::uint8_t>& v, int width, int height) {
  py::array_t<std::uint8_t> a({height, width});
  std::memcpy(a.mutable_data(), v.data(), v.size());
  return a;
}

py::array cells_array(const Cell* cells, std::size_t n) {
  static_assert(sizeof(Cell) == 2 * sizeof(std::int32_t));
  py::array_t<std::int32_t> a({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(2)});
  if (n > 0) std::memcpy(a.mutable_data(), cells, n * sizeof(Cell));
  return a;
}

py::object json_to_py(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

Overrides to_overrides(const py::object& o, const std::string& arg) {
  Overrides out;
  if (o.is_none()) return out;
  const py::object dumps = py::module_::import("json").attr("dumps");
  const auto value_text = [&](const py::handle& v) -> std::string {
    if (py::isinstance<py::str>(v)) return v.cast<std::string>();
    try {
      return dumps(v).cast<std::string>();
    } catch (py::error_already_set&) {
      bad_type(arg, "an override value must be a string, number, bool or list of them", v);
    }
  };
  if (py::isinstance<py::dict>(o)) {
    for (const auto& [k, v] : o.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k)) bad_type(arg, "override keys must be strings like 'planner.dmia.danger_radius'", k);
      out.emplace_back(k.cast<std::string>(), value_text(v));
    }
    return out;
  }
  if (py::isinstance<py::str>(o) || !py::isinstance<py::iterable>(o)) {
    bad_type(arg, "expected None, a dict {key.path: value} or a list of 'key.path=value' strings or (key, value) pairs", o);
  }
  for (const py::handle item : o) {
    if (py::isinstance<py::str>(item)) {
      const std::string kv = item.cast<std::string>();
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) bad_value(arg, "'" + kv + "' is not KEY.PATH=VALUE");
      out.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else if (PySequence_Check(item.ptr()) && py::len(item) == 2) {
      const auto pair = py::reinterpret_borrow<py::sequence>(item);
      if (!py::isinstance<py::str>(pair[0])) bad_type(arg, "an override pair is (key, value) with a string key", pair[0]);
      out.emplace_back(pair[0].cast<std::string>(), value_text(pair[1]));
    } else {
      bad_type(arg, "each override is 'key.path=value' or a (key, value) pair", item);
    }
  }
  return out;
}

GilObject::~GilObject() {
  if (!obj) return;
  py::gil_scoped_acquire gil;
  obj = py::object();
}

namespace {
thread_local std::optional<py::error_already_set> t_planner_exception;
}

void keep_planner_exception(py::error_already_set& e) {
  if (!t_planner_exception) t_planner_exception.emplace(std::move(e));
}
bool has_planner_exception() { return t_planner_exception.has_value(); }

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

// ---- Ctrl-C ---------------------------------------------------------------------------------------
namespace {
extern "C" void on_sigint(int sig) { request_interrupt(sig); }

bool in_main_thread() {
  const py::module_ threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}
}  // namespace

SigintScope::SigintScope() {
  if (!in_main_thread()) return;
  struct sigaction now {};
  if (sigaction(SIGINT, nullptr, &now) != 0 || now.sa_handler == SIG_IGN) return;
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  if (sigaction(SIGINT, &sa, &old_) != 0) return;
  active_ = true;
}

SigintScope::~SigintScope() { restore(); }

void SigintScope::restore() {
  if (!active_) return;
  sigaction(SIGINT, &old_, nullptr);
  active_ = false;
}

bool SigintScope::interrupted() const { return active_ && interrupt_signal() == SIGINT; }

void SigintScope::raise_interrupt(const py::object& summary) {
  const bool was = interrupted();
  restore();
  if (!was) return;
  clear_interrupt();
  PyErr_SetInterrupt();  // hand the signal to Python's own handler
  if (PyErr_CheckSignals() != 0) {
    py::error_already_set e;
    if (e.value()) {
      try {
        e.value().attr("summary") = summary;
      } catch (py::error_already_set&) {  // an exception type without attributes: raise it as it is
      }
    }
    throw e;
  }
}

// ---- Requests ----------------------------------------------------------------------------------
const PlanRequest& PyRequest::get() const {
  if (!live) {
    throw std::runtime_error(
        "this PlanRequest belonged to a planning event that is over; use request.copy() inside solve() to keep one");
  }
  return req;
}

std::shared_ptr<PyRequest> PyRequest::owned(Lattice lat, CostModel cost, Cell start, Cell goal, Path memory,
                                            DangerInfo danger, Termination term, long step, bool memory_infeasible) {
  auto r = std::make_shared<PyRequest>();
  r->lattice = std::make_shared<const Lattice>(std::move(lat));
  r->cost = std::make_shared<const CostModel>(cost);
  r->memory = std::make_shared<const Path>(std::move(memory));
  r->req.lattice = r->lattice.get();
  r->req.cost = r->cost.get();
  r->req.memory = r->memory.get();
  r->req.memory_infeasible = memory_infeasible;
  r->req.start = start;
  r->req.goal = goal;
  r->req.danger = std::move(danger);
  r->req.termination = term;
  r->req.step = step;
  return r;
}

std::shared_ptr<PyRequest> PyRequest::copy() const {
  const PlanRequest& q = get();
  return owned(*q.lattice, *q.cost, q.start, q.goal, q.memory != nullptr ? *q.memory : Path{}, q.danger, q.termination,
               q.step, q.memory_infeasible);
}

}  // namespace dmiasim::py_binding

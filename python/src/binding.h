// Shared pieces of the Python module dmiasim (pybind11): the (x, y) caster, argument conversion
// with errors that name the argument and the rule, Python objects held by C++ objects, the Python
// exception a planner raised, requests, and the Ctrl-C scope. One source file per area binds the
// rest: values.cc (scenarios, models, the cost model, requests, results), planners.cc, sim.cc,
// compare.cc, render.cc; module.cc holds PYBIND11_MODULE and the exception types.
//
// Threads and the GIL: long C++ work (Simulation.run, compare, Planner.solve) runs with the GIL
// released; a Python planner's solve() takes it back for its call (PyPlanner). Every C++ object
// that holds a Python object takes the GIL to let it go (GilObject), since the loop may drop it
// with the GIL released.
//
// A Python exception inside a planner: PyPlanner keeps it (thread-local, the loop runs in the
// calling thread) and throws PlannerError; the run ends with outcome planner_error (outputs of the
// steps so far are still written); the binding then raises the original Python exception.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/cell.h"
#include "cost/cost.h"
#include "lattice/lattice.h"
#include "planner/planner.h"
#include "scenario/loader.h"

#ifndef DMIASIM_VERSION
#define DMIASIM_VERSION "0.0.0"
#endif

namespace py = pybind11;

// ---- Cell <-> (x, y) ---------------------------------------------------------------------------
namespace pybind11::detail {
template <>
struct type_caster<dmiasim::Cell> {
  PYBIND11_TYPE_CASTER(dmiasim::Cell, const_name("tuple[int, int]"));
  bool load(handle src, bool);
  static handle cast(dmiasim::Cell c, return_value_policy, handle) { return make_tuple(c.x, c.y).release(); }
};
}  // namespace pybind11::detail

namespace dmiasim::py_binding {

void bind_values(py::module_& m);
void bind_planners(py::module_& m);
void bind_sim(py::module_& m);
void bind_compare(py::module_& m);
void bind_render(py::module_& m);

// ---- Errors that name the argument and the rule --------------------------------------------------
/// Raises ValueError "`arg`: `rule`".
[[noreturn]] void bad_value(const std::string& arg, const std::string& rule);
/// Raises TypeError "`arg`: `rule` (got TYPE)".
[[noreturn]] void bad_type(const std::string& arg, const std::string& rule, const py::handle& got);
std::string type_name(const py::handle& o);

/// (x, y) of Python ints (or NumPy integers) that fit an int.
Cell to_cell(const py::handle& o, const std::string& arg);
/// A sequence of (x, y) pairs or an (N, 2) integer array.
Path to_path(const py::handle& o, const std::string& arg);
/// A Python int >= lo (bool refused).
long long to_int(const py::handle& o, const std::string& arg, long long lo, long long hi);
/// A finite float in [lo, hi].
double to_number(const py::handle& o, const std::string& arg, double lo, double hi);
/// Every cell of `path` on the lattice (w x h).
void check_inside(const Path& path, int width, int height, const std::string& arg);

/// A lattice whose occupied cells are the non-zero entries of `occupancy` (shape (height, width),
/// row 0 the bottom row): bool, integer or float values of any width; NaN refused.
Lattice lattice_from_array(const py::handle& occupancy, double cell_m, const std::string& arg);

/// A read-only (height, width) view of lattice bytes whose lifetime is tied to `owner`.
py::array byte_view(const std::uint8_t* data, int width, int height, py::handle owner);
py::array byte_copy(const std::vector<std::uint8_t>& v, int width, int height);
/// An (N, 2) int32 array of cells (a copy).
py::array cells_array(const Cell* cells, std::size_t n);

py::object json_to_py(const nlohmann::json& j);
/// None, {key: value}, ["key=value", ...] or [(key, value), ...] (`arg` names the argument).
Overrides to_overrides(const py::object& o, const std::string& arg);

// ---- Python objects held by C++ ---------------------------------------------------------------
/// Holds a Python object; releases it with the GIL taken (the owner may die with the GIL released).
struct GilObject {
  py::object obj;
  explicit GilObject(py::object o) : obj(std::move(o)) {}
  GilObject(const GilObject&) = delete;
  GilObject& operator=(const GilObject&) = delete;
  ~GilObject();
};

// ---- The Python exception a planner raised, kept for the binding to raise again ----------------
void keep_planner_exception(py::error_already_set& e);
bool has_planner_exception();
/// After the loop: raise what a Python planner raised (the original exception), if anything.
void raise_planner_exception();
void forget_planner_exception();
std::string python_error_text(const py::error_already_set& e);

// ---- Ctrl-C ---------------------------------------------------------------------------------------
/// While C++ runs with the GIL released, Python's SIGINT handler cannot run. In the main thread
/// this scope puts a handler in its place that only sets core/interrupt.h's flag, which the
/// simulation loop polls between steps (and the planners during a search); the previous handler
/// comes back at the end. interrupted() says whether Ctrl-C arrived; raise_interrupt() then hands
/// the signal to Python's own handler (by default: KeyboardInterrupt). Elsewhere (another thread,
/// SIGINT ignored) the scope does nothing.
class SigintScope {
 public:
  SigintScope();
  ~SigintScope();
  SigintScope(const SigintScope&) = delete;
  SigintScope& operator=(const SigintScope&) = delete;
  bool interrupted() const;
  /// Restores the handler, clears the flag and runs Python's handler; throws error_already_set
  /// when it raised (with `summary` set on the exception), else returns.
  void raise_interrupt(const py::object& summary);

 private:
  void restore();
  bool active_ = false;
  struct sigaction old_ {};
};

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

  const PlanRequest& get() const;
  static std::shared_ptr<PyRequest> owned(Lattice lat, CostModel cost, Cell start, Cell goal, Path memory,
                                          DangerInfo danger, Termination term, long step,
                                          bool memory_infeasible = false);
  std::shared_ptr<PyRequest> copy() const;
};

}  // namespace dmiasim::py_binding

namespace dmiasim::py_binding {

/// Planners named in Python: a built-in or registered name, or a Python object with solve().
/// Objects are registered for the duration of one call under their `name` attribute (default the
/// class name); a name that is taken already is refused, as register_planner() refuses it.
class RegisteredForCall {
 public:
  RegisteredForCall() = default;
  RegisteredForCall(const RegisteredForCall&) = delete;
  RegisteredForCall& operator=(const RegisteredForCall&) = delete;
  ~RegisteredForCall();
  /// The name to make the planner by. `arg` names the argument in errors.
  std::string add(const py::handle& planner, const std::string& arg);

 private:
  std::vector<std::string> names_;
};

/// make_planner() with the GIL released (a Python planner's factory takes it back); raises the
/// Python exception its reset(seed) raised, and ValueError for an unknown name.
std::unique_ptr<Planner> make_planner_or_raise(const std::string& name, const PlannerSpec& spec, std::uint64_t seed);

}  // namespace dmiasim::py_binding

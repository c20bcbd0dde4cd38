// Planners: the built-in ones by name (make_planner), Python objects with solve(request) in the
// loop (PyPlanner, behind the same checking adapter every registered planner gets), and the
// registry (register_planner refuses a taken name, as compare() does).
#include <limits>
#include <optional>
#include <variant>

#include "binding.h"
#include "model/model.h"
#include "planner/factory.h"
#include "study/compare_report.h"

namespace dmiasim::py_binding {
namespace {

/// A Python object with solve(request) in the loop. solve() may return a PlanResult, a path (a
/// sequence of (x, y) cells or an (N, 2) array; status approximate) or None (no path). What it
/// returns is checked: a path cell outside the lattice or a negative count is a planner error.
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
    const std::string where = "planner '" + name_ + "' at step " + std::to_string(request.step);
    try {
      if (!solve_) solve_ = obj_->obj.attr("solve");
      py::object out = solve_(pr);
      PlanResult res = to_result(out, *request.lattice);
      r->live = false;
      return res;
    } catch (py::error_already_set& e) {
      r->live = false;
      const std::string text = python_error_text(e);
      keep_planner_exception(e);
      throw PlannerError("planner '" + name_ + "' raised at step " + std::to_string(request.step) + ": " + text);
    } catch (const std::exception& e) {  // a return value that is not a result, path or None
      r->live = false;
      throw PlannerError(where + ": " + e.what());
    }
  }

 private:
  static PlanResult to_result(const py::object& out, const Lattice& lat) {
    if (out.is_none()) return PlanResult{};  // NoPath
    PlanResult res;
    if (py::isinstance<PlanResult>(out)) {
      res = out.cast<PlanResult>();
      if (res.iterations < 0 || res.generations < 0 || res.evaluations < 0 || res.local_searches < 0 ||
          res.exact_searches < 0) {
        throw std::runtime_error("solve() returned a PlanResult with a negative count; counts must be >= 0");
      }
    } else if (py::isinstance<py::array>(out) || (PySequence_Check(out.ptr()) && !py::isinstance<py::str>(out))) {
      try {
        res.path = to_path(out, "solve() return value");
      } catch (py::error_already_set& e) {
        throw std::runtime_error(python_error_text(e) + "; return a PlanResult, a sequence of (x, y) cells or None");
      }
      res.status = res.path.empty() ? PlanStatus::NoPath : PlanStatus::Approximate;
    } else {
      throw std::runtime_error("solve() returned a " + type_name(out) +
                               "; return a PlanResult, a sequence of (x, y) cells or None");
    }
    try {
      check_inside(res.path, lat.width(), lat.height(), "solve() path");
    } catch (py::error_already_set& e) {
      throw std::runtime_error(python_error_text(e));
    }
    return res;
  }

  std::shared_ptr<GilObject> obj_;
  py::object solve_;
  std::string name_;
};

std::string python_planner_name(const py::handle& obj) {
  if (py::hasattr(obj, "name")) {
    const py::object n = obj.attr("name");
    if (py::isinstance<py::str>(n)) return n.cast<std::string>();
  }
  return type_name(obj);
}

/// The factory behind a registered Python planner: one PyPlanner per run, after reset(seed).
PlannerFactory python_factory(const py::object& obj, const std::string& name, const std::string& arg) {
  if (!py::hasattr(obj, "solve") || !PyCallable_Check(obj.attr("solve").ptr())) {
    bad_type(arg, "a planner is a name or an object with a solve(request) method", obj);
  }
  auto held = std::make_shared<GilObject>(obj);
  return [held, name](const PlannerSpec& spec, std::uint64_t seed) -> std::unique_ptr<Planner> {
    py::gil_scoped_acquire gil;
    // The planner's own scenario section (planner.<name>), as a dict, before reset(seed).
    if (const auto sec = spec.sections.find(name); sec != spec.sections.end()) {
      const SourceLoc& at = sec->second.loc;
      const std::string where = at.file + ":" + std::to_string(at.line) + ":" + std::to_string(at.col);
      if (!py::hasattr(held->obj, "configure")) {
        throw PlannerError("planner '" + name + "': the scenario gives it a section planner." + name + " (" + where +
                           ") but the planner has no configure(section) method to take it");
      }
      try {
        held->obj.attr("configure")(py::module_::import("json").attr("loads")(sec->second.json));
      } catch (py::error_already_set& e) {
        const std::string text = python_error_text(e);
        keep_planner_exception(e);
        throw PlannerError("planner '" + name + "': configure(planner." + name + " from " + where +
                           ") raised: " + text);
      }
    }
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

bool name_taken(const std::string& name) {
  for (const std::string& n : planner_names()) {
    if (n == name) return true;
  }
  return false;
}

std::string taken_message(const std::string& name) {
  return "planner name '" + name + "' is taken (" + (is_registered_planner(name) ? "registered" : "built in") +
         "); planner names are unique: unregister_planner('" + name + "') first, or give the object another `name`";
}

void register_or_raise(const std::string& name, PlannerFactory f, const std::string& arg) {
  if (name_taken(name)) bad_value(arg, taken_message(name));
  try {
    register_planner(name, std::move(f));
  } catch (const std::invalid_argument& e) {
    bad_value(arg, e.what());
  }
}

}  // namespace

RegisteredForCall::~RegisteredForCall() {
  for (const std::string& n : names_) unregister_planner(n);
}

std::string RegisteredForCall::add(const py::handle& p, const std::string& arg) {
  if (py::isinstance<py::str>(p)) {
    const std::string name = p.cast<std::string>();
    if (!name_taken(name)) {
      std::string known;
      for (const std::string& n : planner_names()) known += (known.empty() ? "" : ", ") + n;
      bad_value(arg, "unknown planner '" + name + "'; known: " + known);
    }
    return name;
  }
  const std::string name = python_planner_name(p);
  register_or_raise(name, python_factory(py::reinterpret_borrow<py::object>(p), name, arg), arg);
  names_.push_back(name);
  return name;
}

std::unique_ptr<Planner> make_planner_or_raise(const std::string& name, const PlannerSpec& spec, std::uint64_t seed) {
  std::unique_ptr<Planner> p;
  forget_planner_exception();
  try {
    py::gil_scoped_release release;  // a registered Python planner's factory takes it back
    p = make_planner(name, spec, seed);
  } catch (const PlannerError&) {  // its reset(seed) raised
    raise_planner_exception();
    throw;
  }
  if (!p) bad_value("planner", "unknown planner '" + name + "'");
  return p;
}

void bind_planners(py::module_& m) {
  py::class_<Planner>(m, "Planner", "A planner made by make_planner(): any name in planner_names()")
      .def_property_readonly("name", [](const Planner& p) { return std::string(p.name()); })
      .def("solve",
           [](Planner& p, const py::object& request) {
             if (!py::isinstance<PyRequest>(request)) bad_type("request", "expected a dmiasim.PlanRequest", request);
             const PlanRequest& q = request.cast<const PyRequest&>().get();
             PlanResult res;
             forget_planner_exception();
             try {
               py::gil_scoped_release release;
               const Stopwatch watch;
               res = p.solve(q);
               res.wall_ms = watch.elapsed_ms();
             } catch (const PlannerError&) {
               raise_planner_exception();
               throw;
             }
             return res;
           },
           py::arg("request"), "Plans for the request (GIL released)")
      .def("reset", &Planner::reset, "Forget incremental state");
  m.def("planner_names", &planner_names, "Built-in and registered planner names");
  m.def(
      "planner_parameters",
      [](const std::string& name) -> py::object {
        const std::optional<SectionSchema> s = planner_section(name);
        if (!s) return py::none();
        py::list keys;
        for (const ParamKey& k : s->keys) {
          py::dict d;
          d["name"] = k.name;
          d["type"] = k.type == ParamType::Int      ? "integer"
                      : k.type == ParamType::Number ? "number"
                      : k.type == ParamType::Name   ? "name"
                                                    : "auto or integer";
          std::visit([&](const auto& v) { d["default"] = v; }, k.default_value);
          if (k.type == ParamType::Int || k.type == ParamType::IntOrAuto)
            d["range"] = py::make_tuple(k.int_lo, k.int_hi);
          if (k.type == ParamType::Number) d["range"] = py::make_tuple(k.lo, k.hi);
          if (k.type == ParamType::Name) d["names"] = k.names;
          if (!k.at_least.empty()) d["at_least"] = k.at_least;
          d["unit"] = k.unit;
          d["help"] = k.help;
          keys.append(d);
        }
        return keys;
      },
      py::arg("name"),
      "The keys of a planner's own scenario section planner.<section> as its registry entry states them "
      "(name, type, default, range or names, unit, help); None for a planner without one");
  m.def("parse_seeds", &parse_seeds, py::arg("text"), "'1-20', '1,3,5' or mixes, as --seeds takes them");
  m.def("make_planner",
        [](const std::string& name, const py::object& scenario, const py::object& seed) {
          PlannerSpec spec;
          std::uint64_t s = 1;
          bool have_seed = false;
          if (!seed.is_none()) {
            s = static_cast<std::uint64_t>(to_int(seed, "seed", 0, std::numeric_limits<long long>::max()));
            have_seed = true;
          }
          if (!scenario.is_none()) {
            if (!py::isinstance<Model>(scenario) && !py::isinstance<ScenarioSpec>(scenario)) {
              bad_type("scenario", "expected None, a ScenarioSpec or a Model", scenario);
            }
            const ScenarioSpec& ss = py::isinstance<Model>(scenario) ? scenario.cast<const Model&>().spec
                                                                     : scenario.cast<const ScenarioSpec&>();
            spec = ss.planner;
            if (!have_seed) s = ss.seed;
          }
          if (!name_taken(name)) {
            std::string known;
            for (const std::string& n : planner_names()) known += (known.empty() ? "" : ", ") + n;
            bad_value("name", "unknown planner '" + name + "'; known: " + known);
          }
          return make_planner_or_raise(name, spec, s);
        },
        py::arg("name"), py::arg("scenario") = py::none(), py::arg("seed") = py::none(),
        "A planner configured from a scenario's (or a Model's) planner section; seed: its stream's seed "
        "(default the scenario's)");
  m.def("register_planner",
        [](const std::string& name, const py::object& planner) {
          register_or_raise(name, python_factory(planner, name, "planner"), "name");
        },
        py::arg("name"), py::arg("planner"),
        "Registers a Python planner (an object with solve(request), optionally reset(seed)) under a name for "
        "Simulation, make_planner and compare, until unregister_planner(name) or the interpreter exits. A name "
        "that is taken (built in or registered) is refused, as compare() refuses it.");
  m.def("unregister_planner", &unregister_planner, py::arg("name"),
        "Removes a registered name; False when it was not registered (built-in names stay)");
  m.def("_unregister_python_planners", [] {
    // atexit: the registry must not outlive the interpreter holding Python objects.
    for (const std::string& n : planner_names()) unregister_planner(n);
    forget_planner_exception();
  });
}

}  // namespace dmiasim::py_binding

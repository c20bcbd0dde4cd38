// Value objects: scenarios and models, the cost model, requests and results, and the free
// functions over them (evaluate, check_path, plan_exact). Every constructor checks its arguments
// as the scenario loader checks the same keys, and says which argument broke which rule.
#include <algorithm>
#include <limits>
#include <sstream>

#include "binding.h"
#include "model/model.h"
#include "planner/astar/astar.h"
#include "planner/factory.h"

namespace dmiasim::py_binding {
namespace {

// The loader's ranges for the same keys (scenario/load/cost.cc, planner.cc): F's weights lie in
// [0, 1e30]; R is 1 .. the largest lattice side.
constexpr double kMaxWeight = 1e30;
constexpr double kMaxCellM = 1e6;

std::string check_text(PathCheck c) { return std::string(to_string(c)); }

PlanStatus parse_status(const py::handle& s) {
  if (!py::isinstance<py::str>(s)) bad_type("status", "expected a status name", s);
  const std::string t = s.cast<std::string>();
  for (PlanStatus p : {PlanStatus::Exact, PlanStatus::Approximate, PlanStatus::Infeasible, PlanStatus::NoPath,
                       PlanStatus::Timeout, PlanStatus::InvalidStart, PlanStatus::InvalidGoal}) {
    if (to_string(p) == t) return p;
  }
  bad_value("status", "'" + t + "' is unknown; use exact, approximate, infeasible, no_path, timeout, invalid_start or invalid_goal");
}

const CostModel& as_cost(const py::handle& o, const std::string& arg) {
  if (!py::isinstance<CostModel>(o)) bad_type(arg, "expected a dmiasim.CostModel", o);
  return o.cast<const CostModel&>();
}

/// A lattice argument: a PlanRequest (its lattice) or an occupancy array.
template <class F>
auto with_lattice(const py::handle& lattice, F&& f) {
  if (py::isinstance<PyRequest>(lattice)) return f(*lattice.cast<const PyRequest&>().get().lattice);
  const Lattice lat = lattice_from_array(lattice, 1.0, "lattice");
  return f(lat);
}

}  // namespace

void bind_values(py::module_& m) {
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
      .def_property_readonly("danger_radius", [](const ScenarioSpec& s) { return scenario_danger_radius(s.planner); })
      .def_property_readonly("start", [](const ScenarioSpec& s) { return s.robot.start; })
      .def_property_readonly("goal", [](const ScenarioSpec& s) { return s.robot.goal; })
      .def(
          "to_dict", [](const ScenarioSpec& s) { return json_to_py(spec_to_json(complete_planner_spec(s))); },
          "The effective scenario (spec_to_json): every key with defaults filled in")
      .def("__repr__", [](const ScenarioSpec& s) { return "<ScenarioSpec " + s.name + ">"; });

  m.def("load_scenario_file",
        [](const py::object& path, const py::object& overrides) {
          if (!py::isinstance<py::str>(path) && !py::hasattr(path, "__fspath__")) {
            bad_type("path", "expected a file name (str or os.PathLike)", path);
          }
          const std::string p = py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
          return load_scenario_file_with_planners(p, to_overrides(overrides, "overrides"));
        },
        py::arg("path"), py::arg("overrides") = py::none(),
        "Loads and validates a scenario file. overrides: {key.path: value} or ['key.path=value', ...], "
        "applied before validation exactly like --set. Raises InputError.");
  m.def("load_scenario_text",
        [](const std::string& yaml, const std::string& file_name, const std::string& base_dir,
           const py::object& overrides) {
          return load_scenario_text_with_planners(yaml, file_name, base_dir, to_overrides(overrides, "overrides"));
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
        return byte_view(md.static_blocked.data(), md.width, md.height, self);
      });
  m.def("compile",
        [](const py::object& spec) {
          if (!py::isinstance<ScenarioSpec>(spec)) bad_type("spec", "expected a ScenarioSpec (load_scenario_file)", spec);
          return std::make_shared<Model>(compile(spec.cast<const ScenarioSpec&>()));
        },
        py::arg("spec"), "Resolves defaults and builds the model. Raises InputError.");

  // ---- cost --------------------------------------------------------------------------------------
  py::class_<CostModel>(m, "CostModel", "F's connectivity, metric and weights (cost/cost.h)")
      .def(py::init([](const py::object& connectivity, const py::object& metric, const py::object& w_distance,
                       const py::object& w_turn, const py::object& w_clearance) {
             CostModel c;
             const long long k = to_int(connectivity, "connectivity", std::numeric_limits<long long>::min(),
                                        std::numeric_limits<long long>::max());
             if (k != 4 && k != 8) bad_value("connectivity", std::to_string(k) + " is not allowed; use 4 or 8");
             c.connectivity = k == 4 ? Connectivity::Four : Connectivity::Eight;
             if (!py::isinstance<py::str>(metric)) bad_type("metric", "expected 'unit' or 'octile'", metric);
             const std::string mt = metric.cast<std::string>();
             if (mt != "unit" && mt != "octile") bad_value("metric", "'" + mt + "' is not allowed; use unit or octile");
             c.metric = mt == "unit" ? Metric::Unit : Metric::Octile;
             c.weights.distance = to_number(w_distance, "w_distance", 0.0, kMaxWeight);
             c.weights.turn = to_number(w_turn, "w_turn", 0.0, kMaxWeight);
             c.weights.clearance = to_number(w_clearance, "w_clearance", 0.0, kMaxWeight);
             return c;
           }),
           py::arg("connectivity") = 8, py::arg("metric") = "unit", py::arg("w_distance") = 1.0,
           py::arg("w_turn") = 1.0, py::arg("w_clearance") = 1.0,
           "connectivity 4 or 8, metric unit or octile, weights finite in [0, 1e30] (as the scenario's cost section)")
      .def_property_readonly("connectivity", [](const CostModel& c) { return static_cast<int>(c.connectivity); })
      .def_property_readonly("metric", [](const CostModel& c) { return c.metric == Metric::Unit ? "unit" : "octile"; })
      .def_property_readonly("w_distance", [](const CostModel& c) { return c.weights.distance; })
      .def_property_readonly("w_turn", [](const CostModel& c) { return c.weights.turn; })
      .def_property_readonly("w_clearance", [](const CostModel& c) { return c.weights.clearance; })
      .def("__repr__", [](const CostModel& c) {
        std::ostringstream s;
        s << "CostModel(connectivity=" << static_cast<int>(c.connectivity) << ", metric='"
          << (c.metric == Metric::Unit ? "unit" : "octile") << "', w_distance=" << c.weights.distance
          << ", w_turn=" << c.weights.turn << ", w_clearance=" << c.weights.clearance << ")";
        return s.str();
      });

  py::class_<CostBreakdown>(m, "CostBreakdown", "F(P) and its parts (paper eq. 2-3)")
      .def_readonly("distance", &CostBreakdown::distance)
      .def_readonly("turns", &CostBreakdown::turns)
      .def_readonly("clearance", &CostBreakdown::clearance, "entered cells next to an occupied cell")
      .def_readonly("clearance_band", &CostBreakdown::band,
                    "the inflation band's share of B (0 on a lattice without a band)")
      .def_readonly("total", &CostBreakdown::total, "F")
      .def_property_readonly("F", [](const CostBreakdown& c) { return c.total; })
      .def("__repr__", [](const CostBreakdown& c) {
        std::ostringstream s;
        s << "CostBreakdown(F=" << c.total << ", distance=" << c.distance << ", turns=" << c.turns
          << ", clearance=" << c.clearance;
        if (c.banded) s << ", clearance_band=" << c.band;
        s << ")";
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
      .def(py::init([](const py::object& occupancy, const py::object& start, const py::object& goal,
                       const py::object& cost, const py::object& memory, const py::object& danger_points,
                       const py::object& danger_radius, const py::object& cell_m) {
             const double cm = to_number(cell_m, "cell_m", 0.0, kMaxCellM);
             if (!(cm > 0.0)) bad_value("cell_m", "must be > 0 (metres per cell)");
             Lattice lat = lattice_from_array(occupancy, cm, "occupancy");
             const Cell s = to_cell(start, "start"), g = to_cell(goal, "goal");
             check_inside({s}, lat.width(), lat.height(), "start");
             check_inside({g}, lat.width(), lat.height(), "goal");
             Path mem = memory.is_none() ? Path{} : to_path(memory, "memory");
             check_inside(mem, lat.width(), lat.height(), "memory");
             DangerInfo d;
             d.points = to_path(danger_points, "danger_points");
             check_inside(d.points, lat.width(), lat.height(), "danger_points");
             d.radius = static_cast<int>(to_int(danger_radius, "danger_radius", 1, kMaxLatticeCells));
             for (Cell c : d.points) {
               const auto it = std::find(mem.begin(), mem.end(), c);
               d.path_indices.push_back(it == mem.end() ? -1 : static_cast<int>(it - mem.begin()));
             }
             return PyRequest::owned(std::move(lat), as_cost(cost, "cost"), s, g, std::move(mem), std::move(d),
                                     Termination{}, -1);
           }),
           py::arg("occupancy"), py::arg("start"), py::arg("goal"), py::arg("cost") = CostModel{},
           py::arg("memory") = py::none(), py::arg("danger_points") = py::list(), py::arg("danger_radius") = 4,
           py::arg("cell_m") = 1.0,
           "A request on a lattice given as a (height, width) array, row 0 the bottom row, non-zero = occupied "
           "(bool, integer or float; NaN refused).")
      .def_property_readonly("start", [](const PyRequest& r) { return r.get().start; })
      .def_property_readonly("goal", [](const PyRequest& r) { return r.get().goal; })
      .def_property_readonly("step", [](const PyRequest& r) { return r.get().step; })
      .def_property_readonly("width", [](const PyRequest& r) { return r.get().lattice->width(); })
      .def_property_readonly("height", [](const PyRequest& r) { return r.get().lattice->height(); })
      .def_property_readonly(
          "memory",
          [](const PyRequest& r) {
            const auto* p = r.get().memory;
            return p ? *p : Path{};
          },
          "The current memory cell P^M from the start to the goal (empty at the first plan)")
      .def_property_readonly(
          "memory_infeasible", [](const PyRequest& r) { return r.get().memory_infeasible; },
          "True when memory is the last event's infeasible answer the robot held on (never driven)")
      .def_property_readonly("danger", [](const PyRequest& r) { return r.get().danger; })
      .def_property_readonly("termination", [](const PyRequest& r) { return r.get().termination; })
      .def_property_readonly("cost", [](const PyRequest& r) { return *r.get().cost; })
      .def_property_readonly(
          "occupancy",
          [](const PyRequest& r) {
            const Lattice& l = *r.get().lattice;
            return byte_copy(l.occupancy(), l.width(), l.height());
          },
          "A copy of the occupancy, shape (height, width), row 0 the bottom row")
      .def(
          "occupied",
          [](const PyRequest& r, const py::object& c) { return r.get().lattice->occupied(to_cell(c, "cell")); },
          py::arg("cell"))
      .def(
          "free", [](const PyRequest& r, const py::object& c) { return r.get().lattice->free(to_cell(c, "cell")); },
          py::arg("cell"))
      .def(
          "move_allowed",
          [](const PyRequest& r, const py::object& a, const py::object& b) {
            return move_allowed(*r.get().cost, *r.get().lattice, to_cell(a, "a"), to_cell(b, "b"));
          },
          py::arg("a"), py::arg("b"), "The single move a->b: adjacency per connectivity, b free, no corner cut")
      .def(
          "evaluate",
          [](const PyRequest& r, const py::object& p) {
            return evaluate(*r.get().cost, *r.get().lattice, to_path(p, "path"));
          },
          py::arg("path"), "F(P) and its breakdown on this request's lattice")
      .def(
          "check",
          [](const PyRequest& r, const py::object& p) {
            return check_text(check_path(*r.get().cost, *r.get().lattice, to_path(p, "path")));
          },
          py::arg("path"), "'ok' or why the path is not valid (cost/cost.h check_path)")
      .def("copy", &PyRequest::copy, "An owned copy that stays valid after the planning event");

  py::class_<PlanResult>(m, "PlanResult", "A planner's answer (planner/planner.h)")
      .def(py::init([](const py::object& path, const py::object& status, const py::object& iterations,
                       const py::object& generations, const py::object& evaluations) {
             PlanResult r;
             if (!path.is_none()) r.path = to_path(path, "path");
             r.status = parse_status(status);
             r.iterations = static_cast<long>(to_int(iterations, "iterations", 0, std::numeric_limits<long>::max()));
             r.generations = static_cast<int>(to_int(generations, "generations", 0, std::numeric_limits<int>::max()));
             r.evaluations = static_cast<long>(to_int(evaluations, "evaluations", 0, std::numeric_limits<long>::max()));
             if (has_path(r.status) && r.path.empty()) {
               bad_value("path", "status '" + std::string(to_string(r.status)) + "' needs a path (start .. goal)");
             }
             return r;
           }),
           py::arg("path") = py::none(), py::arg("status") = "approximate", py::arg("iterations") = 0,
           py::arg("generations") = 0, py::arg("evaluations") = 0,
           "counts are >= 0; status exact or approximate needs a path")
      .def_property_readonly("status", [](const PlanResult& r) { return std::string(to_string(r.status)); })
      .def_property_readonly("has_path", [](const PlanResult& r) { return has_path(r.status); })
      .def_readonly("path", &PlanResult::path)
      .def_readonly("cost", &PlanResult::cost)
      .def_readonly("iterations", &PlanResult::iterations)
      .def_readonly("generations", &PlanResult::generations)
      .def_readonly("radius_used", &PlanResult::radius_used)
      .def_readonly("evaluations", &PlanResult::evaluations)
      .def_readonly("global_fallback", &PlanResult::global_fallback)
      .def_readonly("local_searches", &PlanResult::local_searches)
      .def_readonly("exact_searches", &PlanResult::exact_searches)
      .def_readonly("best_f_per_generation", &PlanResult::best_f_per_generation)
      .def_readonly("wall_ms", &PlanResult::wall_ms)
      .def("__repr__", [](const PlanResult& r) {
        std::ostringstream s;
        s << "PlanResult(" << to_string(r.status) << ", " << r.path.size() << " cells, F=" << r.cost.total << ")";
        return s.str();
      });

  m.def("plan_exact",
        [](const py::object& request) {
          if (!py::isinstance<PyRequest>(request)) bad_type("request", "expected a dmiasim.PlanRequest", request);
          const PlanRequest& q = request.cast<const PyRequest&>().get();
          py::gil_scoped_release release;
          return plan_exact(*q.lattice, *q.cost, q.start, q.goal);
        },
        py::arg("request"), "The optimum F* (A*) for the request");
  m.def("evaluate",
        [](const py::object& cost, const py::object& lattice, const py::object& path) {
          const CostModel& c = as_cost(cost, "cost");
          const Path p = to_path(path, "path");
          return with_lattice(lattice, [&](const Lattice& lat) { return evaluate(c, lat, p); });
        },
        py::arg("cost"), py::arg("lattice"), py::arg("path"),
        "F(P) of any path on a lattice (a PlanRequest or a (height, width) occupancy array, non-zero = occupied)");
  m.def("check_path",
        [](const py::object& cost, const py::object& lattice, const py::object& path) {
          const CostModel& c = as_cost(cost, "cost");
          const Path p = to_path(path, "path");
          return with_lattice(lattice, [&](const Lattice& lat) { return check_text(check_path(c, lat, p)); });
        },
        py::arg("cost"), py::arg("lattice"), py::arg("path"),
        "'ok' or why the path is not valid on the lattice (a PlanRequest or an occupancy array)");
}

}  // namespace dmiasim::py_binding

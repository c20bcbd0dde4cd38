// compare(): `dmiasim compare` from Python, with the CLI's defaults (every planner, seeds 1-20)
// and its options. The options of CompareOptions other than the scenario, planners, seeds, sets
// and progress are bound through one table (kCompareOptions): a new field of CompareOptions
// becomes a keyword of compare() by one line there.
#include <functional>
#include <set>

#include "binding.h"
#include "core/interrupt.h"
#include "planner/factory.h"
#include "sim/outputs.h"
#include "study/compare_report.h"

namespace dmiasim::py_binding {
namespace {

bool to_bool(const py::handle& o, const std::string& arg) {
  if (!PyBool_Check(o.ptr())) bad_type(arg, "expected True or False", o);
  return o.ptr() == Py_True;
}

struct CompareOption {
  const char* name;
  std::function<void(CompareOptions&, const py::handle&)> set;
};

/// Keyword options of compare(), named as the CLI's flags are (--equal-time: equal_time).
const std::vector<CompareOption>& compare_options() {
  static const std::vector<CompareOption> kCompareOptions = {
      {"equal_time", [](CompareOptions& o, const py::handle& v) { o.equal_time = to_bool(v, "equal_time"); }},
      {"equal_evaluations",
       [](CompareOptions& o, const py::handle& v) { o.equal_evaluations = to_bool(v, "equal_evaluations"); }},
  };
  return kCompareOptions;
}

std::vector<std::uint64_t> to_seeds(const py::object& seeds) {
  if (seeds.is_none()) return parse_seeds("1-20");  // the CLI's default
  if (py::isinstance<py::str>(seeds)) return parse_seeds(seeds.cast<std::string>());
  if (PyIndex_Check(seeds.ptr())) bad_type("seeds", "expected an iterable of ints or a text like '1-20'", seeds);
  if (!py::isinstance<py::iterable>(seeds)) bad_type("seeds", "expected an iterable of ints or a text like '1-20'", seeds);
  std::vector<std::uint64_t> out;
  for (const py::handle s : seeds) {
    out.push_back(static_cast<std::uint64_t>(
        to_int(s, "seeds[" + std::to_string(out.size()) + "]", 0, std::numeric_limits<long long>::max())));
  }
  if (out.empty()) bad_value("seeds", "give at least one seed");
  return out;
}

CompareResult compare(const py::object& scenario, const py::object& planners, const py::object& seeds,
                      const py::object& sets, const py::object& progress, const py::object& out, bool force,
                      const py::kwargs& options) {
  RegisteredForCall registered;
  CompareOptions o;
  if (!py::isinstance<py::str>(scenario) && !py::hasattr(scenario, "__fspath__")) {
    bad_type("scenario", "expected a scenario file name", scenario);
  }
  o.scenario = py::str(py::module_::import("os").attr("fspath")(scenario)).cast<std::string>();
  if (planners.is_none()) {
    o.planners = planner_names();  // the CLI's default: every planner it knows
  } else {
    if (py::isinstance<py::str>(planners) || !py::isinstance<py::iterable>(planners)) {
      bad_type("planners", "expected a list of planner names and planner objects", planners);
    }
    for (const py::handle p : planners) {
      o.planners.push_back(registered.add(p, "planners[" + std::to_string(o.planners.size()) + "]"));
    }
    if (o.planners.empty()) bad_value("planners", "give at least one planner");
  }
  std::set<std::string> seen;
  for (const auto& n : o.planners) {
    if (!seen.insert(n).second) bad_value("planners", "planner '" + n + "' is given twice; each planner is one row");
  }
  o.seeds = to_seeds(seeds);
  o.sets = to_overrides(sets, "sets");
  for (const auto& [key, value] : options) {
    const std::string k = py::str(key).cast<std::string>();
    bool known = false;
    for (const CompareOption& opt : compare_options()) {
      if (k == opt.name) {
        opt.set(o, value);
        known = true;
      }
    }
    if (!known) {
      std::string names;
      for (const CompareOption& opt : compare_options()) names += std::string(names.empty() ? "" : ", ") + opt.name;
      throw py::type_error("compare() got an unknown option '" + k + "'; its options: scenario, planners, seeds, sets, "
                           "progress, out, force, " + names);
    }
  }
  if (!progress.is_none() && !PyCallable_Check(progress.ptr())) bad_type("progress", "expected None or a callable(done, total)", progress);
  std::string dir;
  if (!out.is_none()) {
    // As the CLI: the output folder is checked before the runs, and again when it is written.
    // A bad scenario or override is said first, as the CLI does.
    (void)load_scenario_file_with_planners(o.scenario, o.sets);
    dir = checked_output_dir(py::str(py::module_::import("os").attr("fspath")(out)).cast<std::string>(), force,
                             "compare.json");
  }
  SigintScope scope;
  struct Stop {};
  std::size_t runs_done = 0, runs_total = 0;
  o.progress = [&](std::size_t done, std::size_t total) {
    runs_done = done;
    runs_total = total;
    if (has_planner_exception()) throw Stop{};  // a Python planner raised: stop after its run
    if (scope.interrupted()) throw Stop{};      // Ctrl-C: the run in progress ended as interrupted
    if (!progress.is_none()) {
      py::gil_scoped_acquire gil;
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
    py::dict summary;
    summary["outcome"] = "interrupted";
    summary["runs_done"] = runs_done;
    summary["runs_total"] = runs_total;
    scope.raise_interrupt(summary);
    throw std::runtime_error("compare stopped");  // not reached: one of the two raised
  } catch (const PlannerError&) {
    raise_planner_exception();
    throw;
  }
  res.options.progress = nullptr;  // it refers to this call's arguments
  if (scope.interrupted()) {
    // run_compare() itself stops on the signal (the run in progress dropped, the finished ones
    // kept): Ctrl-C in Python is KeyboardInterrupt all the same, with what was done.
    py::dict summary;
    summary["outcome"] = "interrupted";
    summary["runs_done"] = res.runs.size();
    summary["runs_total"] = res.planned_runs;
    scope.raise_interrupt(summary);
    throw std::runtime_error("compare stopped");  // not reached: raise_interrupt raised
  }
  if (!dir.empty()) write_compare(res, dir, force);
  return res;
}

}  // namespace

void bind_compare(py::module_& m) {
  py::class_<CompareRow>(m, "CompareRow", "One Table 1 row (study/compare.h)")
      .def_readonly("planner", &CompareRow::planner)
      .def_readonly("runs", &CompareRow::runs)
      .def_readonly("reached", &CompareRow::reached)
      .def_readonly("distance", &CompareRow::distance)
      .def_readonly("turns", &CompareRow::turns)
      .def_readonly("clearance", &CompareRow::clearance)
      .def_readonly("f", &CompareRow::f)
      .def_readonly("success", &CompareRow::success)
      .def_readonly("collisions", &CompareRow::collisions)
      .def_readonly("wait_steps", &CompareRow::wait_steps)
      .def_readonly("replans", &CompareRow::replans)
      .def_readonly("danger_replans", &CompareRow::danger_replans)
      .def_readonly("events", &CompareRow::events)
      .def_readonly("median_ms", &CompareRow::median_ms)
      .def_readonly("p95_ms", &CompareRow::p95_ms)
      .def_readonly("ratio_events", &CompareRow::ratio_events)
      .def_readonly("events_without_path", &CompareRow::events_without_path)
      .def_readonly("global_fallbacks", &CompareRow::global_fallbacks)
      .def_readonly("infeasible_events", &CompareRow::infeasible_events)
      .def_readonly("evaluations", &CompareRow::evaluations)
      .def_readonly("evaluations_median", &CompareRow::evaluations_median)
      .def_readonly("ratio_mean", &CompareRow::ratio_mean)
      .def_readonly("ratio_median", &CompareRow::ratio_median);
  py::class_<CompareResult>(m, "CompareResult")
      .def_readonly("scenario_name", &CompareResult::scenario_name)
      .def_readonly("rows", &CompareResult::rows)
      .def("row",
           [](const CompareResult& r, const std::string& planner) {
             for (const CompareRow& row : r.rows) {
               if (row.planner == planner) return row;
             }
             throw py::key_error("no row for planner '" + planner + "'");
           },
           py::arg("planner"))
      .def("table", &compare_table, "The fixed-width table dmiasim compare prints")
      .def("markdown", &compare_markdown)
      .def("csv", &compare_csv)
      .def("to_dict", [](const CompareResult& r) { return json_to_py(compare_json(r)); }, "compare.json's object")
      .def("write", [](const CompareResult& r, const std::string& dir, bool force) { write_compare(r, dir, force); },
           py::arg("dir"), py::arg("force") = false, "compare.json, compare.csv, compare-phases.csv and compare.md into dir")
      .def("__str__", &compare_table);

  std::string doc =
      "Every planner on every seed, closed loop, on identical obstacle motion: `dmiasim compare` with the CLI's "
      "defaults. planners: names and Python planner objects (named by their `name` attribute; None: every name in "
      "planner_names(), as the CLI). seeds: an iterable of ints or '1-20' (None: 1-20, as the CLI). sets: overrides "
      "for every run (--set). progress(done, total) is called after every run. out: write compare.json, .csv, "
      "-phases.csv and .md there (--out; force: --force). Options:";
  for (const CompareOption& opt : compare_options()) doc += std::string(" ") + opt.name + "=False";
  doc += " (--equal-time, --equal-evaluations: ais gets dmia's time or evaluations per event). Ctrl-C stops it "
         "within a step and raises KeyboardInterrupt.";
  m.def("compare", &compare, py::arg("scenario"), py::arg("planners") = py::none(), py::arg("seeds") = py::none(),
        py::arg("sets") = py::none(), py::arg("progress") = py::none(), py::arg("out") = py::none(),
        py::arg("force") = false, doc.c_str());
}

}  // namespace dmiasim::py_binding

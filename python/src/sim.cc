// The simulation loop from Python: the Gymnasium-style reset()/step() (observation, reward,
// terminated, truncated, info), the action mode in which the caller drives the robot one move at
// a time, run() with or without outputs, and the state as NumPy views and Python values.

#include <cmath>
#include <limits>

#include "core/interrupt.h"
#include "planner/factory.h"
#include "scenario/spec.h"
#include "sim.h"
#include "sim/outputs.h"
#ifdef DMIASIM_HAVE_RENDER
#include "render/frame_renderer.h"
#endif

namespace dmiasim::py_binding {

const Lattice& PySimulation::known() const {
  const SimState& s = sim().state();
  return model().spec.robot.sensor_range_m > 0.0 ? s.perceived : s.lattice;
}

void PySimulation::check_readable(const char* what) const {
  if (busy && busy_thread != PyThread_get_thread_ident()) {
    throw std::runtime_error(std::string("Simulation.") + what + ": this simulation is in use by another thread (its " +
                             busy_call + " is running); one call at a time per Simulation: use one per thread or "
                             "guard it with a lock");
  }
}

InUse::InUse(PySimulation& ps, const char* what) : ps_(ps) {
  if (ps.busy) {
    if (ps.busy_thread == PyThread_get_thread_ident()) {
      throw std::runtime_error(std::string("Simulation.") + what + " was called while this simulation's " + ps.busy_call +
                               " is running in the same thread (from inside its planner's solve() or reset()); a "
                               "planner must not drive the simulation that asks it");
    }
    ps.check_readable(what);
  }
  ps.busy = true;
  ps.busy_thread = PyThread_get_thread_ident();
  ps.busy_call = std::string(what);
}

InUse::~InUse() { ps_.busy = false; }

namespace {

/// The action mode's planner: at any planning event it keeps the robot where a replan would
/// start (a one-cell path), so the robot moves only by the caller's actions (Simulation::drive).
class HoldPlanner final : public Planner {
 public:
  std::string_view name() const override { return "action"; }
  PlanResult solve(const PlanRequest& request) override {
    PlanResult r;
    r.status = PlanStatus::Approximate;
    r.path = {request.start};
    r.cost = evaluate(*request.cost, *request.lattice, r.path);
    return r;
  }
};

std::shared_ptr<const Model> as_model(const py::object& o) {
  if (py::isinstance<Model>(o)) return o.cast<std::shared_ptr<Model>>();
  if (py::isinstance<ScenarioSpec>(o)) return std::make_shared<const Model>(compile(o.cast<const ScenarioSpec&>()));
  if (py::isinstance<py::str>(o) || py::hasattr(o, "__fspath__")) {
    const std::string p = py::str(py::module_::import("os").attr("fspath")(o)).cast<std::string>();
    return std::make_shared<const Model>(compile(load_scenario_file_with_planners(p, {})));
  }
  bad_type("scenario", "expected a Model, a ScenarioSpec or a scenario file name", o);
}

/// A fresh core for `model` (with `seed` when given: the model is compiled again from its spec
/// with that seed) and the planner `planner_source` names.
std::shared_ptr<SimCore> make_core(std::shared_ptr<const Model> model, const py::object& planner_source, bool action_mode,
                                   std::optional<std::uint64_t> seed) {
  auto core = std::make_shared<SimCore>();
  if (seed && *seed != model->spec.seed) {
    ScenarioSpec spec = model->spec;
    spec.seed = *seed;
    model = std::make_shared<const Model>(compile(spec));
  }
  if (action_mode) {
    core->model = std::move(model);
    core->sim = std::make_unique<Simulation>(*core->model, std::make_unique<HoldPlanner>());
    return core;
  }
  std::string name = model->spec.planner.algorithm;
  // A Python object is registered only while its planner is made (make_planner wraps it in the
  // checking adapter every registered planner gets), so one object can serve many simulations.
  RegisteredForCall registered;
  if (!planner_source.is_none()) name = registered.add(planner_source, "planner");
  if (name != model->spec.planner.algorithm) {
    // As --planner does: the spec names the planner, so the simulation's termination (the clonal
    // planners' generation cap and budget) and summary.json follow the planner actually used.
    auto copy = std::make_shared<Model>(*model);
    copy->spec.planner.algorithm = name;
    model = std::move(copy);
  }
  core->model = std::move(model);
  std::unique_ptr<Planner> p = make_planner_or_raise(name, core->model->spec.planner, core->model->spec.seed);
  core->sim = std::make_unique<Simulation>(*core->model, std::move(p));
  return core;
}

std::unique_ptr<PySimulation> make_simulation(const py::object& scenario, const py::object& planner, bool actions) {
  if (actions && !planner.is_none()) {
    bad_value("planner", "must be None with actions=True (the caller's actions drive the robot, no planner does)");
  }
  auto ps = std::make_unique<PySimulation>();
  ps->scenario_source = scenario;
  ps->planner_source = planner;
  ps->action_mode = actions;
  ps->core = make_core(as_model(scenario), planner, actions, std::nullopt);
  return ps;
}

/// Runs `f` with the GIL released; a planner failure ends the run (outcome planner_error) and the
/// Python exception that caused it is raised.
template <class F>
void guarded(PySimulation& ps, F&& f) {
  forget_planner_exception();
  Simulation& sim = ps.sim();
  {
    py::gil_scoped_release release;
    try {
      f();
    } catch (const PlannerError& e) {  // from start()/step(); run() ends the run itself
      sim.fail(e.what());
    }
  }
  if (sim.state().outcome == Outcome::PlannerError) {
    raise_planner_exception();
    throw PlannerError(sim.state().error);
  }
}

Path remaining_memory(const SimState& s) {
  if (s.memory.empty()) return {};
  return Path(s.memory.begin() + static_cast<std::ptrdiff_t>(s.path_index), s.memory.end());
}

FramesMode parse_frames(const std::string& f) {
  if (const std::optional<FramesMode> mode = frames_mode_named(f)) return *mode;
  bad_value("frames", "'" + f + "' is not allowed; use none, events or every");
}

py::object keep_alive_capsule(const std::shared_ptr<SimCore>& core) {
  return py::capsule(new std::shared_ptr<SimCore>(core), [](void* p) { delete static_cast<std::shared_ptr<SimCore>*>(p); });
}

/// A read-only view of `n` values of type T at `data`, kept alive by `core`.
template <class T>
py::array state_view(const T* data, py::ssize_t n, const std::shared_ptr<SimCore>& core) {
  py::array a(py::dtype::of<T>(), {n}, {static_cast<py::ssize_t>(sizeof(T))}, data, keep_alive_capsule(core));
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// Refreshes the cached live views when the core (reset) or a lattice buffer changed.
void refresh_views(PySimulation& ps) {
  const SimState& s = ps.sim().state();
  const Lattice& lat = s.lattice;
  const Lattice& known = ps.known();
  if (!ps.lattice_view || ps.lattice_data != lat.occupancy().data()) {
    ps.lattice_view = byte_view(lat.occupancy().data(), lat.width(), lat.height(), keep_alive_capsule(ps.core));
    ps.lattice_data = lat.occupancy().data();
  }
  if (!ps.known_view || ps.known_data != known.occupancy().data()) {
    ps.known_view = &known == &lat ? ps.lattice_view
                                   : byte_view(known.occupancy().data(), known.width(), known.height(), keep_alive_capsule(ps.core));
    ps.known_data = known.occupancy().data();
  }
  if (!ps.robot_m_view) {
    ps.robot_m_view = state_view<double>(s.robot_m.data(), 2, ps.core);
    static_assert(sizeof(Cell) == 2 * sizeof(int));
    ps.robot_cell_view = state_view<int>(&s.robot_cell.x, 2, ps.core);
  }
}

void drop_views(PySimulation& ps) {
  ps.lattice_view = py::object();
  ps.known_view = py::object();
  ps.robot_m_view = py::object();
  ps.robot_cell_view = py::object();
  ps.lattice_data = ps.known_data = nullptr;
}

py::dict observation(PySimulation& ps) {
  refresh_views(ps);
  const SimState& s = ps.sim().state();
  py::dict obs;
  obs["lattice"] = ps.lattice_view;
  obs["known_lattice"] = ps.known_view;
  obs["robot_m"] = ps.robot_m_view;
  obs["robot_cell"] = ps.robot_cell_view;
  const std::size_t from = std::min(s.path_index, s.memory.size());
  obs["memory"] = cells_array(s.memory.data() + from, s.memory.size() - from);
  const DangerInfo d = ps.sim().danger_now();
  obs["danger"] = cells_array(d.points.data(), d.points.size());
  return obs;
}

/// The run ended by the step limit or a signal (Gymnasium's truncated), not in a state of the
/// task itself (terminated: reached, the goal unreachable for good, a physics error).
bool truncated_now(const PySimulation& ps) {
  const SimState& s = ps.sim().state();
  if (s.outcome == Outcome::Interrupted) return true;
  return (s.outcome == Outcome::Timeout || s.outcome == Outcome::NoPath) && s.step >= ps.model().spec.max_steps &&
         ps.model().spec.max_steps > 0;
}

py::dict info(PySimulation& ps, long sim_steps) {
  const Simulation& sim = ps.sim();
  const SimState& s = sim.state();
  py::dict d;
  d["step"] = s.step;
  d["time_s"] = s.time_s;
  d["outcome"] = py::str(std::string(to_string(s.outcome)));
  d["waiting"] = py::str(std::string(to_string(s.waiting)));
  py::list events;
  const auto& evs = sim.events();
  for (std::size_t i = ps.events_seen; i < evs.size(); ++i) events.append(py::cast(evs[i]));
  ps.events_seen = evs.size();
  d["events"] = events;
  d["executed_f"] = s.executed.total;
  if (ps.action_mode) d["sim_steps"] = sim_steps;
  return d;
}

py::tuple transition(PySimulation& ps, long sim_steps) {
  const SimState& s = ps.sim().state();
  const double reward = -(s.executed.total - ps.executed_f);
  ps.executed_f = s.executed.total;
  const bool over = ps.sim().done();
  const bool trunc = over && truncated_now(ps);
  py::dict obs = observation(ps);
  return py::make_tuple(obs, reward, over && !trunc, trunc, info(ps, sim_steps));
}

void start_locked(PySimulation& ps) {
  ps.started = true;
  SigintScope scope;  // the first plan of a big map may take a while
  guarded(ps, [&] { ps.sim().start(); });
  ps.events_seen = 0;
  ps.executed_f = ps.sim().state().executed.total;
  if (scope.interrupted()) {
    ps.sim().interrupt();
    scope.raise_interrupt(json_to_py(summary_json(ps.sim(), DMIASIM_VERSION)));
  }
}

/// The action: None (stay), a direction 0..7 (counter-clockwise from +x: E, NE, N, NW, W, SW,
/// S, SE) or the neighbouring cell (x, y) itself.
std::optional<Cell> action_target(const PySimulation& ps, const py::object& action) {
  if (action.is_none()) return std::nullopt;
  const Cell at = ps.sim().state().robot_cell;
  Cell to;
  if (PyIndex_Check(action.ptr()) && !PyBool_Check(action.ptr())) {
    const auto d = static_cast<int>(to_int(action, "action", 0, 7));
    to = Cell{at.x + kDirX[d], at.y + kDirY[d]};
  } else {
    to = to_cell(action, "action");
  }
  const int dx = to.x - at.x, dy = to.y - at.y;
  if ((dx == 0 && dy == 0) || dx < -1 || dx > 1 || dy < -1 || dy > 1) {
    bad_value("action", "(" + std::to_string(to.x) + ", " + std::to_string(to.y) + ") is not a neighbour of the robot's cell (" +
                            std::to_string(at.x) + ", " + std::to_string(at.y) + "); give None, a direction 0..7 or a neighbouring cell");
  }
  const CostModel& cost = ps.model().spec.cost;
  if (dx != 0 && dy != 0 && cost.connectivity == Connectivity::Four) {
    bad_value("action", "a diagonal move is not allowed with cost.connectivity 4; use directions 0, 2, 4, 6");
  }
  const Lattice& lat = ps.known();
  if (!lat.inside(to)) {
    bad_value("action", "(" + std::to_string(to.x) + ", " + std::to_string(to.y) + ") lies outside the " +
                            std::to_string(lat.width()) + "x" + std::to_string(lat.height()) + " lattice");
  }
  return to;
}

py::tuple step_action(PySimulation& ps, const py::object& action) {
  const std::optional<Cell> target = action_target(ps, action);
  Simulation& sim = ps.sim();
  const SimState& s = sim.state();
  std::string refused;
  Path path{s.robot_cell};
  if (target) {
    if (move_allowed(ps.model().spec.cost, ps.known(), s.robot_cell, *target)) {
      path.push_back(*target);
    } else {
      refused = ps.known().occupied(*target) ? "occupied" : "corner cut";
    }
  }
  long steps = 0;
  guarded(ps, [&] {
    sim.drive(std::move(path));
    // One move: sim steps until the robot stands at a cell centre again (one step when it stays).
    do {
      sim.step();
      ++steps;
    } while (!sim.done() && (s.approaching || s.robot_m != ps.known().centre(s.robot_cell)));
  });
  py::tuple t = transition(ps, steps);
  if (!refused.empty()) t[4].cast<py::dict>()["refused"] = refused;
  return t;
}

py::object run_impl(PySimulation& ps, const py::object& out, bool force, const std::string& frames, bool dump_lattice,
                    std::optional<int> width_px) {
  InUse use(ps, "run()");
  if (ps.started) throw std::runtime_error("run() runs a fresh simulation: it has started already; call reset() first");
  if (ps.action_mode) throw std::runtime_error("run() needs a planner; in action mode drive the robot with step(action)");
  const FramesMode frames_mode = parse_frames(frames);
  if (out.is_none() && (frames_mode != FramesMode::None || dump_lattice)) {
    bad_value(frames_mode != FramesMode::None ? "frames" : "dump_lattice", "needs out (the folder the files go to)");
  }
  Simulation& sim = ps.sim();
  sim.keep_events(true);
  nlohmann::json summary;
  SigintScope scope;
  if (out.is_none()) {
    ps.started = true;
    guarded(ps, [&] { sim.run(); });
    const OutputOptions nothing_written;  // out=None: frames none, no lattice dumps
    summary = summary_json(sim, DMIASIM_VERSION, &nothing_written);
  } else {
    if (!py::isinstance<py::str>(out) && !py::hasattr(out, "__fspath__")) bad_type("out", "expected a folder name", out);
    // Python's frames and dump_lattice arguments always decide; the scenario's output: section does not.
    OutputOptions oo = output_options(ps.model().spec.output, {frames_mode, dump_lattice},
                                      py::str(py::module_::import("os").attr("fspath")(out)).cast<std::string>(), force,
                                      DMIASIM_VERSION);
#ifdef DMIASIM_HAVE_RENDER
    std::unique_ptr<FrameRenderer> renderer;
    if (oo.frames != FramesMode::None) {
      OutputSpec os = ps.model().spec.output;
      if (width_px) {
        if (*width_px < 16 || *width_px > 16384) bad_value("width_px", "must be 16 to 16384");
        os.frame_width_px = *width_px;
        os.pixels_per_cell = 0;
      }
      renderer = make_frame_renderer(ps.model(), frame_size(ps.model(), os));
      oo.frame_writer = [&renderer](const Snapshot& s, const std::string& p) { renderer->write_png(s, p); };
    }
#else
    (void)width_px;
    if (oo.frames != FramesMode::None) bad_value("frames", "frames need the renderer, which this build lacks");
#endif
    ps.started = true;
    // run_and_write() with the events kept: Python reads sim.events after any run.
    RunWriter writer(oo);
    struct Detach {
      Simulation& sim;
      SimObserver* observer;
      ~Detach() { sim.remove_observer(observer); }
    } detach{sim, &writer};
    sim.add_observer(&writer);
    // The outputs of the steps so far are written before a planner's exception is raised again.
    guarded(ps, [&] {
      sim.run();
      summary = writer.finish(sim);
    });
  }
  ps.events_seen = sim.events().size();
  ps.executed_f = sim.state().executed.total;
  py::object result = json_to_py(summary);
  if (sim.state().outcome == Outcome::Interrupted) scope.raise_interrupt(result);
  return result;
}

}  // namespace

void bind_sim(py::module_& m) {
  py::class_<PlanEvent>(m, "PlanEvent", "One planning event (a line of events.jsonl)")
      .def_readonly("index", &PlanEvent::index)
      .def_readonly("step", &PlanEvent::step)
      .def_readonly("time_s", &PlanEvent::time_s)
      .def_property_readonly("trigger", [](const PlanEvent& e) { return std::string(to_string(e.trigger)); })
      .def_readonly("danger", &PlanEvent::danger)
      .def_readonly("planner", &PlanEvent::planner)
      .def_readonly("start", &PlanEvent::start)
      .def_readonly("old_path", &PlanEvent::old_path)
      .def_readonly("result", &PlanEvent::result)
      .def("__repr__", [](const PlanEvent& e) {
        return "<PlanEvent " + std::to_string(e.index) + " step " + std::to_string(e.step) + " " +
               std::string(to_string(e.trigger)) + " " + std::string(to_string(e.result.status)) + ">";
      });

  py::class_<PySimulation>(m, "Simulation",
                           "The fixed-step loop (sim/simulation.h) with a Gymnasium-style interface: reset(seed) -> "
                           "(observation, info), step(action=None) -> (observation, reward, terminated, truncated, "
                           "info). planner: None (the scenario's), a name, or a Python object with solve(request). "
                           "actions=True: no planner, step(action) drives the robot one move at a time.")
      .def(py::init(&make_simulation), py::arg("scenario"), py::arg("planner") = py::none(), py::arg("actions") = false)
      .def(
          "reset",
          [](PySimulation& ps, const py::object& seed, const py::object& options) {
            InUse use(ps, "reset()");
            if (!options.is_none() && !(py::isinstance<py::dict>(options) && py::len(options) == 0)) {
              bad_value("options",
                        "no reset options exist; pass None (set scenario keys with load_scenario_file's overrides)");
            }
            std::optional<std::uint64_t> s;
            if (!seed.is_none())
              s = static_cast<std::uint64_t>(to_int(seed, "seed", 0, std::numeric_limits<long long>::max()));
            // The model the simulation was made from, with the new seed: reset(seed=k) runs the
            // scenario as --set seed=k would.
            std::shared_ptr<const Model> base = ps.core->model;
            if (!s) s = base->spec.seed;
            drop_views(ps);
            ps.renderer = py::object();
            ps.renderer_model = nullptr;
            ps.core = make_core(base, ps.planner_source, ps.action_mode, s);
            ps.started = false;
            start_locked(ps);
            return py::make_tuple(observation(ps), info(ps, 0));
          },
          py::arg("seed") = py::none(), py::arg("options") = py::none(),
          "Starts the run again (step 0: the initial plan) and returns (observation, info). seed: the scenario's "
          "seed for this run (obstacle motion and the planner's stream); None keeps the current one.")
      .def(
          "step",
          [](PySimulation& ps, const py::object& action) {
            InUse use(ps, "step()");
            if (!ps.started) start_locked(ps);
            Simulation& sim = ps.sim();
            if (sim.done()) {
              throw std::runtime_error("step(): the run is over (outcome " +
                                       std::string(to_string(sim.state().outcome)) + "); call reset() to run again");
            }
            if (ps.action_mode) return step_action(ps, action);
            if (!action.is_none())
              bad_value("action", "only with Simulation(..., actions=True); a planner drives this robot");
            guarded(ps, [&] { sim.step(); });
            return transition(ps, 1);
          },
          py::arg("action") = py::none(),
          "One step: (observation, reward, terminated, truncated, info). reward = minus the increase of the "
          "executed F. With actions=True, action is None (stay one step), a direction 0..7 or a neighbouring "
          "cell, and one call is one move (sim steps until the robot stands at a cell centre).")
      .def(
          "start",
          [](PySimulation& ps) {
            InUse use(ps, "start()");
            if (ps.started)
              throw std::runtime_error("start(): the simulation has started already; call reset() to run again");
            start_locked(ps);
          },
          "Step 0: the initial plan (also done by reset() and the first step()/advance())")
      .def(
          "advance",
          [](PySimulation& ps) {
            InUse use(ps, "advance()");
            if (!ps.started) start_locked(ps);
            Simulation& sim = ps.sim();
            if (sim.done()) return false;
            if (ps.action_mode) throw std::runtime_error("advance() needs a planner; in action mode use step(action)");
            bool more = false;
            guarded(ps, [&] { more = sim.step(); });
            return more;
          },
          "One step without an observation: False once the run is over (the cheapest loop)")
      .def("run", &run_impl, py::arg("out") = py::none(), py::arg("force") = false, py::arg("frames") = "none",
           py::arg("dump_lattice") = false, py::arg("width_px") = py::none(),
           "Runs to the end (GIL released) and returns the summary (summary.json's object). With out, writes "
           "the run's outputs there as `dmiasim run` does. sim.events holds every event afterwards. Ctrl-C stops "
           "it after the step in progress and raises KeyboardInterrupt (its `summary`: outcome interrupted). A "
           "Python planner's exception ends the run with outcome planner_error, the outputs so far written, and is "
           "raised again.")
      .def_property_readonly("action_mode", [](const PySimulation& ps) { return ps.action_mode; })
      .def_property_readonly("done",
                             [](const PySimulation& ps) {
                               ps.check_readable("done");
                               return ps.sim().done();
                             })
      .def_property_readonly("outcome",
                             [](const PySimulation& ps) {
                               ps.check_readable("outcome");
                               return std::string(to_string(ps.sim().state().outcome));
                             })
      .def_property_readonly("error",
                             [](const PySimulation& ps) {
                               ps.check_readable("error");
                               return ps.sim().state().error;
                             })
      .def_property_readonly(
          "step_index",
          [](const PySimulation& ps) {
            ps.check_readable("step_index");
            return ps.sim().state().step;
          },
          "The last step done")
      .def_property_readonly("time_s",
                             [](const PySimulation& ps) {
                               ps.check_readable("time_s");
                               return ps.sim().state().time_s;
                             })
      .def_property_readonly("model",
                             [](const PySimulation& ps) { return std::const_pointer_cast<Model>(ps.core->model); })
      .def_property_readonly("planner_name",
                             [](const PySimulation& ps) { return std::string(ps.sim().planner().name()); })
      .def_property_readonly(
          "lattice",
          [](PySimulation& ps) {
            ps.check_readable("lattice");
            refresh_views(ps);
            return ps.lattice_view;
          },
          "The true occupancy, a read-only view without copy (shape (height, width), row 0 the bottom row), live "
          "as the simulation steps; it keeps the simulation's state alive")
      .def_property_readonly(
          "known_lattice",
          [](PySimulation& ps) {
            ps.check_readable("known_lattice");
            refresh_views(ps);
            return ps.known_view;
          },
          "What the robot knows (the perceived lattice with robot.sensor_range_m > 0), a view like lattice")
      .def_property_readonly(
          "robot",
          [](const PySimulation& ps) {
            ps.check_readable("robot");
            const SimState& s = ps.sim().state();
            const RobotSpec& r = ps.model().spec.robot;
            py::dict d;
            d["position_m"] = py::make_tuple(s.robot_m.x(), s.robot_m.y());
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
          },
          "The robot: position_m, cell, radius_m, speed_mps, start, goal, cells_entered (count), waiting, wait_steps, "
          "executed F")
      .def_property_readonly(
          "bodies",
          [](const PySimulation& ps) {
            ps.check_readable("bodies");
            const Snapshot snap = ps.sim().snapshot();
            const SimState& s = ps.sim().state();
            py::list out;
            for (std::size_t i = 0; i < snap.bodies.size(); ++i) {
              const BodySnapshot& b = snap.bodies[i];
              py::dict d;
              d["id"] = b.id;
              const ObstacleKind& kind = obstacle_kind(b.motion);
              d["motion"] = kind.name;  // the kind's name, as the scenario's type: spells it
              // The kind's own keys as the effective scenario writes them (a registered kind's too).
              nlohmann::json own = nlohmann::json::object();
              const ScenarioSpec& spec = ps.model().spec;
              const std::size_t spec_index = static_cast<std::size_t>(ps.model().obstacles[i].spec_index);
              if (kind.write && spec_index < spec.obstacles.size()) kind.write(spec.obstacles[spec_index], own);
              d["params"] = json_to_py(own);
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
                for (const Vec2& v : poly) pl.append(py::make_tuple(v.x(), v.y()));
                polys.append(pl);
              }
              d["polygons_m"] = polys;
              py::list circles;
              for (std::size_t k = 0; k < b.outline.circle_centres_m.size(); ++k) {
                const Vec2& c = b.outline.circle_centres_m[k];
                circles.append(py::make_tuple(py::make_tuple(c.x(), c.y()), b.outline.circle_radii_m[k]));
              }
              d["circles_m"] = circles;
              out.append(d);
            }
            return out;
          },
          "Every obstacle: id, motion (its kind), params (the kind's own keys, as the effective scenario writes "
          "them), fixed, present, the lattice cells it overlaps, its outline")
      .def_property_readonly(
          "memory",
          [](const PySimulation& ps) {
            ps.check_readable("memory");
            return remaining_memory(ps.sim().state());
          },
          "The memory cell P^M from the robot's current cell to the goal")
      .def_property_readonly(
          "danger",
          [](const PySimulation& ps) {
            ps.check_readable("danger");
            return ps.sim().danger_now();
          },
          "The danger points on the memory cell now (Definitions 2-3, the loop's own check) and R")
      .def_property_readonly(
          "danger_radius", [](const PySimulation& ps) { return scenario_danger_radius(ps.model().spec.planner); },
          "R in cells (planner.dmia.danger_radius)")
      .def_property_readonly(
          "events",
          [](const PySimulation& ps) {
            ps.check_readable("events");
            return ps.sim().events();
          },
          "Every planning event of the run so far (after step(), run() and run(out=...))")
      .def_property_readonly(
          "collisions",
          [](const PySimulation& ps) {
            ps.check_readable("collisions");
            py::list out;
            for (const Collision& c : ps.sim().state().collisions) out.append(py::make_tuple(c.step, c.id));
            return out;
          },
          "(step, obstacle id) of every collision")
      .def_property_readonly("replans",
                             [](const PySimulation& ps) {
                               ps.check_readable("replans");
                               return ps.sim().state().replans;
                             })
      .def_property_readonly("danger_signals",
                             [](const PySimulation& ps) {
                               ps.check_readable("danger_signals");
                               return ps.sim().state().danger_signals;
                             })
      .def_property_readonly("executed",
                             [](const PySimulation& ps) {
                               ps.check_readable("executed");
                               return ps.sim().state().executed;
                             })
      .def(
          "request",
          [](const PySimulation& ps) {
            ps.check_readable("request()");
            Simulation::RequestParts r = ps.sim().request_now();
            return PyRequest::owned(ps.known(), ps.model().spec.cost, r.start, ps.model().spec.robot.goal,
                                    std::move(r.memory), std::move(r.danger), r.termination, r.step,
                                    r.memory_infeasible);
          },
          "An owned PlanRequest for this moment, exactly as the simulation would ask its planner if it planned now "
          "(start, remaining memory cell, danger points, R, termination)")
      .def(
          "evaluate",
          [](const PySimulation& ps, const py::object& p) {
            ps.check_readable("evaluate()");
            return evaluate(ps.model().spec.cost, ps.known(), to_path(p, "path"));
          },
          py::arg("path"), "F(P) on the lattice the robot knows now")
      .def("summary", [](const PySimulation& ps) {
        ps.check_readable("summary()");
        return json_to_py(summary_json(ps.sim(), DMIASIM_VERSION));
      });
}

}  // namespace dmiasim::py_binding

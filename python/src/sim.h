// The Simulation as Python holds it (sim.cc binds it; render.cc draws it).
#pragma once

#include <memory>
#include <string>

#include "binding.h"
#include "model/model.h"
#include "sim/simulation.h"

namespace dmiasim::py_binding {

/// What NumPy views of a simulation keep alive: the model and the simulation (its state).
struct SimCore {
  std::shared_ptr<const Model> model;
  std::unique_ptr<Simulation> sim;
};

/// One Python Simulation. reset() replaces `core` (views made before keep the old one alive).
/// One call at a time: `busy` is set (under the GIL) while a call that steps the simulation runs
/// with the GIL released; another thread's call, or a call from inside this simulation's own
/// planner, is refused with RuntimeError rather than let two callers step one Box2D world.
struct PySimulation {
  std::shared_ptr<SimCore> core;
  py::object scenario_source;  ///< the Model (or spec) the simulation was made from
  py::object planner_source;   ///< None, a name or a Python planner object (reset() makes it again)
  bool action_mode = false;
  bool started = false;

  bool busy = false;
  unsigned long busy_thread = 0;
  std::string busy_call;

  // The observation: live views made once per core (their base holds the core, not this object).
  py::object lattice_view, known_view, robot_m_view, robot_cell_view;
  const std::uint8_t* lattice_data = nullptr;
  const std::uint8_t* known_data = nullptr;
  std::size_t events_seen = 0;  ///< events already handed out in an info dict
  double executed_f = 0.0;      ///< executed F when the last observation was made (the reward's base)

  // render_frame()'s renderer, kept for this simulation's model and width.
  py::object renderer;
  const Model* renderer_model = nullptr;
  int renderer_width = -1;

  Simulation& sim() const { return *core->sim; }
  const Model& model() const { return *core->model; }
  const Lattice& known() const;

  /// Raises RuntimeError when another call is stepping this simulation (reading is allowed from
  /// the planner's own solve(), which runs inside that call, in the same thread).
  void check_readable(const char* what) const;
};

/// Marks a PySimulation busy for one call (see PySimulation); raises when it is busy already.
class InUse {
 public:
  InUse(PySimulation& ps, const char* what);
  ~InUse();
  InUse(const InUse&) = delete;
  InUse& operator=(const InUse&) = delete;

 private:
  PySimulation& ps_;
};

}  // namespace dmiasim::py_binding

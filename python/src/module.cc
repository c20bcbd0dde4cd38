// The Python module dmiasim._dmiasim: the exception types and the areas (binding.h lists them).
// python/dmiasim/__init__.py re-exports it and adds render_frame(), write_png() and
// scenarios_dir().
#include "binding.h"
#include "core/error.h"
#include "planner/factory.h"
#include "sim/outputs.h"
#ifdef DMIASIM_HAVE_RENDER
#include "render/offscreen.h"
#endif

using namespace dmiasim;
using namespace dmiasim::py_binding;

namespace {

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

  bind_values(m);
  bind_planners(m);
  bind_sim(m);
  bind_compare(m);
  bind_render(m);
}

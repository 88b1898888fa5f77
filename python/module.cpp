// The `lcnp` Python module (pybind11): the Session, the C-space grid as a NumPy view, the pushing
// simulator, the car planner and batch results. docs/python.md has examples.
#include "core/car/car_scene.h"
#include "core/scene/scene_io.h"
#include "core/util/files.h"
#include "python/py_errors.h"

#include <pybind11/stl.h>

namespace lcnp::py {
void registerPush(pybind11::module_& m);
void registerSession(pybind11::module_& m);
void registerBatch(pybind11::module_& m);
} // namespace lcnp::py

#ifndef LCNP_VERSION
#define LCNP_VERSION "0"
#endif

PYBIND11_MODULE(lcnp, m) {
  m.doc() = "LCNP Studio: Local Control around a Nominal Path (task-level pushing strategies).";
  m.attr("__version__") = LCNP_VERSION;
  lcnp::py::registerErrors(m);
  lcnp::py::registerPush(m);
  lcnp::py::registerSession(m);
  lcnp::py::registerBatch(m);
  m.def("asset_dir", &lcnp::assetDir, "The assets folder in use ($LCNP_ASSETS, the installed copy's, or the source tree's).");
  m.def("environments", &lcnp::listEnvironments, "Names of the library's pushing scenes.");
  m.def("shapes", &lcnp::listShapes, "Ids of the library's shapes.");
  m.def("car_scenes", &lcnp::listCarScenes, "Names of the library's car scenes.");
}

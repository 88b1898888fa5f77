// lcnp.Session over core/session/session.h, and the C-space grid as a buffer (NumPy view, no copy).
#include "core/car/car_scene.h"
#include "core/exec/runlog.h"
#include "core/scene/scene_io.h"
#include "core/session/session.h"
#include "core/cspace/cspace.h"
#include "core/util/error.h"
#include "python/py_errors.h"
#include "python/py_json.h"

#include <pybind11/stl.h>

namespace lcnp::py {

namespace pyb = pybind11;
using namespace pybind11::literals;
using nlohmann::json;

namespace {

// The Python object holds the grid by shared_ptr (the Session's snapshots share it); it is never
// written through (the buffer is read-only).
using Grid = OccupancyGrid;
pyb::object gridObject(const std::shared_ptr<const OccupancyGrid>& g) {
  return g ? pyb::cast(std::const_pointer_cast<OccupancyGrid>(g)) : pyb::none();
}

json poseJson(const Pose2& p) { return {{"x", p.x}, {"y", p.y}, {"theta_deg", radToDeg(p.theta)}}; }
json cellJson(Cell c) { return json::array({c.i, c.j, c.k}); }

json planJson(const PlannedPath& p) {
  json w = json::array(), cells = json::array(), segs = json::array();
  for (const Pose2& q : p.waypoints) w.push_back(poseJson(q));
  for (Cell c : p.cells) cells.push_back(cellJson(c));
  for (const PathSegment& s : p.segments)
    segs.push_back({{"dir", s.dir}, {"from", cellJson(s.from)}, {"to", cellJson(s.to)}, {"steps", s.steps}});
  return {{"found", p.found}, {"reason", p.reason}, {"start_cell", cellJson(p.start_cell)},
          {"goal_cell", cellJson(p.goal_cell)}, {"cells", cells}, {"segments", segs}, {"waypoints", w},
          {"gray_cells", p.gray_cells}, {"expanded", p.expanded}, {"plan_ms", p.ms}};
}

// A string (library name or path, also a pathlib.Path) or a dict (a scene document).
void loadArg(Session& s, pyb::handle scene) {
  if (pyb::isinstance<pyb::dict>(scene)) {
    const json j = fromPython(scene);
    pyb::gil_scoped_release nogil;
    if (j.value("format", std::string()) == "lcnp-car-scene/1") s.setCarScene(parseCarScene(j, "<dict>"));
    else s.setScene(parseScene(j, "<dict>"));
    return;
  }
  const std::string ref = pyb::str(pyb::module_::import("os").attr("fspath")(scene)).cast<std::string>();
  pyb::gil_scoped_release nogil;
  s.loadScene(ref);  // a car scene name or file turns the session to the car domain
}

// A long Session call: GIL released, Ctrl-C cancels. The Session reports a cancelled C-space build or
// a dropped queued call as std::runtime_error("cancelled…"); Python gets lcnp.Cancelled for both.
template <class F>
auto sessionCall(Session& s, F f) -> decltype(f()) {
  return longCall(
      [f = std::move(f)]() mutable {
        try {
          return f();
        } catch (const InputError&) {
          throw;
        } catch (const std::runtime_error& e) {
          if (std::string(e.what()).rfind("cancelled", 0) == 0) throw Cancelled();
          throw;
        }
      },
      [&s] { s.cancel(); });
}

void registerGrid(pyb::module_& m) {
  pyb::class_<Grid, std::shared_ptr<Grid>>(m, "CSpace", pyb::buffer_protocol(),
                    "The 2+1D occupancy grid (1 = occupied), read-only. numpy.asarray(grid) views its storage "
                    "without a copy, shape (nt, ny, nx): [k, j, i] is the cell at slice angle k·2π/nt, "
                    "y index j, x index i. The view keeps the grid alive.")
      .def_buffer([](Grid& g) {
        const GridSpec& s = g.spec;
        return pyb::buffer_info(g.occ.data(), 1, pyb::format_descriptor<uint8_t>::format(), 3,
                                {s.nt, s.ny, s.nx},
                                {pyb::ssize_t(s.nx) * s.ny, pyb::ssize_t(s.nx), pyb::ssize_t(1)}, true);
      })
      .def_property_readonly("nx", [](const Grid& g) { return g.spec.nx; })
      .def_property_readonly("ny", [](const Grid& g) { return g.spec.ny; })
      .def_property_readonly("nt", [](const Grid& g) { return g.spec.nt; })
      .def_property_readonly("shape", [](const Grid& g) { return pyb::make_tuple(g.spec.nt, g.spec.ny, g.spec.nx); })
      .def_property_readonly("workspace", [](const Grid& g) {
        const Box2& w = g.spec.workspace;
        return pyb::make_tuple(w.xmin, w.ymin, w.xmax, w.ymax);
      })
      .def_property_readonly("dx", [](const Grid& g) { return g.spec.dx(); })
      .def_property_readonly("dy", [](const Grid& g) { return g.spec.dy(); })
      .def_property_readonly("dtheta", [](const Grid& g) { return g.spec.dtheta(); })
      .def_property_readonly("occupied_count", [](const Grid& g) { return g.occupiedCount(); })
      .def_property_readonly("data_address", [](const Grid& g) { return reinterpret_cast<uintptr_t>(g.occ.data()); },
                             "address of the first cell (to check that a view shares the storage)")
      .def("cell_centre", [](const Grid& g, int i, int j, int k) { return g.spec.cellCentre({i, j, k}); }, "i"_a, "j"_a,
           "k"_a)
      .def("cell_of", [](const Grid& g, const Pose2& p) -> std::optional<std::tuple<int, int, int>> {
        auto c = g.spec.cellOf(p);
        if (!c) return std::nullopt;
        return std::make_tuple(c->i, c->j, c->k);
      }, "pose"_a, "(i, j, k) of the cell holding pose, None off the grid")
      .def("context", [](const Grid& g, int i, int j, int k) { return g.context({i, j, k}); }, "i"_a, "j"_a, "k"_a,
           "6-bit neighbour occupancy: +x, −x, +y, −y, +θ, −θ (bit 0 = +x)");
}

} // namespace

void registerSession(pyb::module_& m) {
  registerGrid(m);
  pyb::class_<Session>(m, "Session",
                       "The engine facade the CLI, the studio and the web server drive (core/session/session.h). "
                       "Long calls release the GIL; cancel() (from another thread) or Ctrl-C stops them.")
      .def(pyb::init([](pyb::object scene) {
             auto s = std::make_unique<Session>();
             if (!scene.is_none()) loadArg(*s, scene);
             return s;
           }),
           "scene"_a = pyb::none())
      .def("load", &loadArg, "scene"_a,
           "Loads a library name ('peg-in-hole', 'parallel-park'), a file path, or a scene dict (a pushing scene, "
           "or a car scene with format 'lcnp-car-scene/1'); selects its first task.")
      .def("select_task", &Session::selectTask, "id"_a = "", pyb::call_guard<pyb::gil_scoped_release>())
      .def("set_start", [](Session& s, double x, double y, double th) { s.setStart({x, y, degToRad(th)}); }, "x"_a,
           "y"_a, "theta_deg"_a = 0.0, pyb::call_guard<pyb::gil_scoped_release>())
      .def("set_goal", [](Session& s, double x, double y, double th) { s.setGoal({x, y, degToRad(th)}); }, "x"_a,
           "y"_a, "theta_deg"_a = 0.0, pyb::call_guard<pyb::gil_scoped_release>())
      .def(
          "add_obstacle",
          [](Session& s, const std::string& id, pyb::object polygon, pyb::object wall) {
            json cmd = {{"cmd", "add_obstacle"}, {"obstacle", {{"id", id}}}};
            if (!polygon.is_none()) {
              json p = fromPython(polygon, "/obstacle/polygon");
              cmd["obstacle"]["polygon"] = p.is_array() ? json{{"outer", p}} : p;
            }
            if (!wall.is_none()) cmd["obstacle"]["wall"] = fromPython(wall, "/obstacle/wall");
            pyb::gil_scoped_release nogil;
            s.execute(cmd);
          },
          "id"_a, "polygon"_a = pyb::none(), "wall"_a = pyb::none(),
          "An obstacle from a polygon ([[x, y], …] or {'outer', 'holes'}) or a wall "
          "({'from': [x, y], 'to': [x, y], 'thickness': t}), table frame, metres.")
      .def("move_obstacle", [](Session& s, const std::string& id, double dx, double dy) { s.moveObstacle(id, {dx, dy}); },
           "id"_a, "dx"_a, "dy"_a, pyb::call_guard<pyb::gil_scoped_release>())
      .def("remove_obstacle", &Session::removeObstacle, "id"_a, pyb::call_guard<pyb::gil_scoped_release>())
      .def("set_param", [](Session& s, const std::string& name, pyb::object v) {
             const json j = fromPython(v, "/" + name);
             pyb::gil_scoped_release nogil;
             s.setParam(name, j);
           }, "name"_a, "value"_a)
      .def("set_params", [](Session& s, pyb::dict d) {
             const json j = fromPython(d);
             pyb::gil_scoped_release nogil;
             s.setParams(j);
           }, "values"_a, "Sets several parameters, all or none.")
      .def_property_readonly("params", [](const Session& s) { return toPython(s.params().toJson()); },
                             "{name: value} of every parameter (a copy; set with set_param / set_params).")
      .def_static("param_specs", [] { return toPython(paramSpecsJson()); },
                  "Every parameter: name, label, kind, default, min, max, choices, unit, group, help.")
      .def("set_backend", [](Session& s, const std::string& name, pyb::object opts) {
             const json o = opts.is_none() ? json::object() : fromPython(opts, "/options");
             pyb::gil_scoped_release nogil;
             s.setBackend(name, o);
           }, "name"_a, "options"_a = pyb::none())
      .def_static("backends", &Session::backends)
      .def("build_cspace", [](Session& s) {
             sessionCall(s, [&s] { s.buildCSpace(); });
             return gridObject(s.snapshot()->occupancy);
           }, "Builds the C-space of the selected task's object (cached); returns it (a CSpace).")
      .def_property_readonly("cspace", [](const Session& s) -> pyb::object {
             return gridObject(s.snapshot()->occupancy);
           }, "The C-space grid built last (a CSpace), None before build_cspace().")
      .def("plan", [](Session& s) { return toPython(planJson(sessionCall(s, [&s] { return s.plan(); }))); },
           "Plans the nominal path; a dict (found, reason, cells, segments, waypoints, plan_ms…).")
      .def("step", [](Session& s) { return toPython(toJson(sessionCall(s, [&s] { return s.step(); }))); },
           "One sense–context–act cycle; the log record as a dict.")
      .def("run", [](Session& s) { return toPython(toJson(sessionCall(s, [&s] { return s.run(); }))); },
           "Runs to the end, or until pause() / cancel(); the run's metrics as a dict.")
      .def("run_car", [](Session& s, bool paths) {
             return toPython(carRunToJson(sessionCall(s, [&s] { return s.runCar(); }), paths));
           }, "paths"_a = true, "Plans and tracks the car scene (car domain); the result as `lcnp car --json`.")
      .def("pause", &Session::pause, "Stops a run after its current cycle; run() continues it.")
      .def("cancel", &Session::cancel, "Stops whatever is running and drops queued work (any thread).")
      .def("reset", &Session::reset, pyb::call_guard<pyb::gil_scoped_release>(),
           "Drops the run; the next step starts again from the start.")
      .def("clear_controllers", &Session::clearControllers, pyb::call_guard<pyb::gil_scoped_release>())
      .def("wait_idle", [](Session& s) { longCall([&s] { s.waitIdle(); }, {}); })
      .def_property_readonly("busy", &Session::busy)
      .def("snapshot", [](const Session& s, bool scene) { return toPython(toJson(*s.snapshot(), scene)); },
           "scene"_a = true, "The latest state as a dict (status, task, path, run, metrics, trail…).")
      .def("trail", [](const Session& s) { return s.snapshot()->trail; },
           "The run's true poses so far (lcnp.Pose, radians).")
      .def("run_log", [](const Session& s) {
             std::vector<LogRecord> log;
             {
               pyb::gil_scoped_release nogil;
               log = s.runLog();
             }
             pyb::list l;
             for (const LogRecord& r : log) l.append(toPython(toJson(r)));
             return l;
           }, "The run's log records (dicts, one per cycle, as `lcnp run --log` writes them).")
      .def("save_run_log", [](const Session& s, const std::string& path) { writeRunLog(path, s.runLog()); }, "path"_a,
           pyb::call_guard<pyb::gil_scoped_release>(), "Writes the run log as JSON Lines.")
      .def("execute", [](Session& s, pyb::dict cmd) {
             const json c = fromPython(cmd);
             return toPython(sessionCall(s, [&s, c] { return s.execute(c); }));
           }, "cmd"_a, "One JSON command as the web API's (e.g. {'cmd': 'improve', 'rounds': 3}); its result dict.");
}

} // namespace lcnp::py

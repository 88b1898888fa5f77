// Batch results and files: `lcnp bench tasks` as rows, results.csv and run logs read back, the car
// planner on a scene, and a CancelToken for stopping them from another thread.
#include "core/car/car_run.h"
#include "core/car/car_scene.h"
#include "core/experiment/batch.h"
#include "core/exec/runlog.h"
#include "core/util/error.h"
#include "python/py_errors.h"
#include "python/py_json.h"

#include <pybind11/stl.h>


namespace lcnp::py {

namespace pyb = pybind11;
using namespace pybind11::literals;
using nlohmann::json;

namespace {

/// Python's CancelToken: core's token (a flag its copies share), cancelled from any thread.
struct PyCancel {
  CancelToken token = CancelToken::flag();
};

// The caller's token, or a fresh one that only Ctrl-C fires.
CancelToken tokenOf(const PyCancel* c) { return c ? c->token : CancelToken::flag(); }

// One row with the column names of results.csv (docs/experiments.md).
pyb::dict rowDict(const BatchRow& r) {
  const BatchCombo& c = r.combo;
  return pyb::dict("index"_a = c.index, "scene"_a = c.scene, "task"_a = c.task, "object"_a = c.object,
                   "shape"_a = c.shape, "method"_a = c.method, "seed"_a = c.seed, "success"_a = r.success,
                   "pushes"_a = r.pushes, "pusher_distance_m"_a = r.pusher_distance, "contexts"_a = r.contexts,
                   "controllers_built"_a = r.controllers_built, "replans"_a = r.replans, "stuck"_a = r.stuck,
                   "limit_cycles"_a = r.limit_cycles, "idle_pushes"_a = r.idle_pushes, "position_error_m"_a = r.position_error,
                   "theta_error_deg"_a = radToDeg(r.theta_error), "wall_ms"_a = r.wall_ms, "failure"_a = r.failure);
}

pyb::list rowsList(const std::vector<BatchRow>& rows) {
  pyb::list l;
  for (const BatchRow& r : rows) l.append(rowDict(r));
  return l;
}

CarScene carSceneArg(pyb::handle scene) {
  if (pyb::isinstance<pyb::dict>(scene)) return parseCarScene(fromPython(scene), "<dict>");
  const std::string ref = pyb::str(pyb::module_::import("os").attr("fspath")(scene)).cast<std::string>();
  return loadCarScene(resolveCarScenePath(ref));
}

} // namespace

void registerBatch(pyb::module_& m) {
  pyb::class_<PyCancel>(m, "CancelToken", "Pass to bench_tasks / run_car; cancel() from any thread stops them.")
      .def(pyb::init<>())
      .def("cancel", [](PyCancel& t) { t.token.cancel(); })
      .def_property_readonly("cancelled", [](const PyCancel& t) { return t.token.cancelled(); });

  m.def(
      "bench_tasks",
      [](const std::string& tasks, const std::string& shapes, int seeds, std::optional<std::vector<std::string>> methods,
         std::optional<std::vector<std::string>> scenes, pyb::object params, int jobs, PyCancel* cancel,
         const std::string& profile) {
        BatchSpec spec;
        spec.profile = profile;
        spec.tasks = tasks;
        spec.shapes = shapes;
        if (seeds < 1 || seeds > 100000) throw InputError("", "/seeds", "expects a count from 1 to 100000");
        spec.seeds = seeds;
        if (methods) spec.methods = *methods;
        if (scenes) spec.scenes = *scenes;
        if (!params.is_none()) spec.params = fromPython(params, "/params");
        if (jobs < 0 || jobs > 1024) throw InputError("", "/jobs", "expects a count from 0 (all cores) to 1024");
        const auto units = batchUnits(enumerateCombos(spec));
        BatchRunOptions opt;
        opt.jobs = jobs;
        opt.cancel = tokenOf(cancel);
        const CancelToken token = opt.cancel;
        const BatchResult res = longCall([&] { return runUnits(units, spec, opt); }, [token] { token.cancel(); });
        return rowsList(res.rows);
      },
      "tasks"_a = "*", "shapes"_a = "*", "seeds"_a = 5, "methods"_a = pyb::none(), "scenes"_a = pyb::none(),
      "params"_a = pyb::none(), "jobs"_a = 0, "cancel"_a = nullptr, "profile"_a = "default",
      "`lcnp bench tasks`: every (scene/task, seed, method) of the library (or `scenes`) matching the globs, on "
      "`jobs` threads (0 = all cores); one dict per run with the columns of results.csv. A cancelled batch "
      "(CancelToken, Ctrl-C) starts no new run and returns the finished rows.");

  m.def("read_results_csv", [](const std::string& path) { return rowsList(readResultsCsv(path)); }, "path"_a,
        "Reads a results.csv written by `lcnp bench tasks` (rows as bench_tasks returns them).");
  m.def(
      "summarize_rows",
      [](pyb::list rows) {
        std::vector<BatchRow> rs;
        for (pyb::handle h : rows) {
          pyb::dict d = h.cast<pyb::dict>();
          BatchRow r;
          r.combo.index = d["index"].cast<int>();
          r.combo.scene = d["scene"].cast<std::string>();
          r.combo.task = d["task"].cast<std::string>();
          r.combo.method = d["method"].cast<std::string>();
          r.combo.seed = d["seed"].cast<int>();
          r.success = d["success"].cast<bool>();
          r.pushes = d["pushes"].cast<int>();
          r.pusher_distance = d["pusher_distance_m"].cast<double>();
          r.contexts = d["contexts"].cast<int>();
          r.controllers_built = d["controllers_built"].cast<int>();
          r.replans = d["replans"].cast<int>();
          r.stuck = d["stuck"].cast<int>();
          r.limit_cycles = d["limit_cycles"].cast<int>();
          if (d.contains("idle_pushes")) r.idle_pushes = d["idle_pushes"].cast<int>();
          r.wall_ms = d["wall_ms"].cast<double>();
          rs.push_back(r);
        }
        return toPython(summarizeRows(rs));
      },
      "rows"_a, "The summary of `lcnp bench tasks` (summary.json: per method, scene and task) of some rows.");

  m.def(
      "read_run_log",
      [](const std::string& path) {
        pyb::list l;
        for (const LogRecord& r : readRunLog(path)) l.append(toPython(toJson(r)));
        return l;
      },
      "path"_a, "Reads a run log (JSON Lines, `lcnp run --log`); one dict per cycle.");

  m.def(
      "run_car",
      [](pyb::object scene, pyb::dict options, bool paths, PyCancel* cancel) {
        const CarScene sc = carSceneArg(scene);
        CarOptions opt;
        const json o = fromPython(options, "/options");
        for (const auto& [k, v] : o.items()) {
          const std::string w = "/options/" + k;
          if (k == "rmax") opt.rmax = v.get<int>();
          else if (k == "kmax") opt.kmax = v.get<int>();
          else if (k == "cell_xy") opt.cell_xy = v.get<double>();
          else if (k == "cell_theta_deg") opt.cell_theta = degToRad(v.get<double>());
          else if (k == "delta_t") opt.delta_t = v.get<double>();
          else if (k == "seed") opt.seed = v.get<uint64_t>();
          else if (k == "track_steps") opt.track_steps = v.get<int>();
          else if (k == "track") opt.track = v.get<bool>();
          else if (k == "holonomic") opt.holonomic = v.get<bool>();
          else
            throw InputError("", w,
                             "unknown option (rmax, kmax, cell_xy, cell_theta_deg, delta_t, seed, track_steps, track, "
                             "holonomic)");
        }
        opt.cancel = tokenOf(cancel);
        const CancelToken token = opt.cancel;
        const CarRunResult r = longCall([&] { return runCarScene(sc, opt); }, [token] { token.cancel(); });
        return toPython(carRunToJson(r, paths));
      },
      "scene"_a, "options"_a = pyb::dict(), "paths"_a = true, "cancel"_a = nullptr,
      "The car planner (§4.3, docs/car.md) on a car scene (name, path or dict): backchaining with the k–δ "
      "table and tracking; the result as `lcnp car --json` (metres and degrees), with the paths when asked.");
}

} // namespace lcnp::py

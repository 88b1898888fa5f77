// The pushing simulator in Python: Pose, PushAction, PushParams, PushEnvironment, simulate_push, and
// replay_push over recorded real pushes. SI units as in core/push/push.h (metres, radians).
#include "core/push/push.h"
#include "core/push/replay.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"
#include "python/py_errors.h"
#include "python/py_json.h"

#include <pybind11/stl.h>

#include <filesystem>

namespace lcnp::py {

namespace pyb = pybind11;
using namespace pybind11::literals;
using nlohmann::json;

namespace {

// A polygon from Python: [[x, y], …] (the outer loop) or {"outer": […], "holes": [[…], …]}.
Polygon polygonArg(pyb::handle h, const std::string& where) {
  json j = fromPython(h, where);
  if (j.is_array()) j = json{{"outer", j}};
  return polygonFromJson(j, "", where);
}

pyb::dict replayDict(const ReplayResult& r) { return toPython(replayResultJson(r)); }

std::mt19937_64& defaultRng() {
  thread_local std::mt19937_64 rng(1);
  return rng;
}

} // namespace

void registerPush(pyb::module_& m) {
  pyb::class_<Pose2>(m, "Pose", "A planar pose: x, y in metres, theta in radians.")
      .def(pyb::init([](double x, double y, double theta) { return Pose2{x, y, theta}; }), "x"_a = 0.0, "y"_a = 0.0,
           "theta"_a = 0.0)
      .def(pyb::init([](pyb::tuple t) {
             if (t.size() != 3) throw InputError("", "", "a Pose tuple is (x, y, theta)");
             return Pose2{t[0].cast<double>(), t[1].cast<double>(), t[2].cast<double>()};
           }),
           "xyt"_a)
      .def_readwrite("x", &Pose2::x)
      .def_readwrite("y", &Pose2::y)
      .def_readwrite("theta", &Pose2::theta)
      .def_property_readonly("theta_deg", [](const Pose2& p) { return radToDeg(p.theta); })
      .def("__iter__", [](const Pose2& p) { return pyb::iter(pyb::make_tuple(p.x, p.y, p.theta)); })
      .def("__eq__", [](const Pose2& a, const Pose2& b) { return a.x == b.x && a.y == b.y && a.theta == b.theta; })
      .def("__repr__", [](const Pose2& p) {
        return "Pose(x=" + std::to_string(p.x) + ", y=" + std::to_string(p.y) + ", theta=" + std::to_string(p.theta) + ")";
      });
  pyb::implicitly_convertible<pyb::tuple, Pose2>();

  pyb::class_<PushAction>(m, "PushAction",
                          "A push: the pusher tip moves from (x, y) by (dx, dy), table frame, metres "
                          "(the four numbers of `lcnp push --action`).")
      .def(pyb::init([](double x, double y, double dx, double dy) { return PushAction{{x, y}, {dx, dy}}; }), "x"_a,
           "y"_a, "dx"_a, "dy"_a)
      .def_property("start", [](const PushAction& a) { return pyb::make_tuple(a.start.x, a.start.y); },
                    [](PushAction& a, std::pair<double, double> v) { a.start = {v.first, v.second}; })
      .def_property("delta", [](const PushAction& a) { return pyb::make_tuple(a.delta.x, a.delta.y); },
                    [](PushAction& a, std::pair<double, double> v) { a.delta = {v.first, v.second}; })
      .def("__repr__", [](const PushAction& a) {
        return "PushAction(" + std::to_string(a.start.x) + ", " + std::to_string(a.start.y) + ", " +
               std::to_string(a.delta.x) + ", " + std::to_string(a.delta.y) + ")";
      });

  pyb::class_<PushParams>(m, "PushParams", "Simulator settings (core/push/push.h); defaults as the engine's.")
      .def(pyb::init<>())
      .def_readwrite("mu_contact", &PushParams::mu_contact, "pusher–object friction μ_c")
      .def_readwrite("mu_support", &PushParams::mu_support, "object–table friction μ")
      .def_readwrite("pusher_radius", &PushParams::pusher_radius, "metres; 0 = a point pusher")
      .def_readwrite("step", &PushParams::step, "pusher advance per integration step, metres")
      .def_readwrite("weight", &PushParams::weight, "m·g of the object, N")
      .def_property(
          "support", [](const PushParams& p) { return p.support.kind == SupportKind::Hull ? "hull" : p.support.kind == SupportKind::Random3 ? "random3" : "points"; },
          [](PushParams& p, const std::string& s) {
            if (s == "hull") p.support = SupportModel{SupportKind::Hull, {}, {}};
            else if (s == "random3") p.support = SupportModel{SupportKind::Random3, {}, {}};
            else throw InputError("", "/support", "support is 'hull' or 'random3' (or set_support_points)");
          },
          "'hull', 'random3' or 'points' (set_support_points)")
      .def(
          "set_support_points",
          [](PushParams& p, const std::vector<std::pair<double, double>>& pts, std::vector<double> weights) {
            if (pts.empty()) throw InputError("", "/support/points", "needs at least one point");
            if (weights.empty()) weights.assign(pts.size(), 1.0 / pts.size());
            if (weights.size() != pts.size()) throw InputError("", "/support/weights", "one weight per point");
            SupportModel s{SupportKind::Points, {}, weights};
            for (auto [x, y] : pts) s.points.push_back({x, y});
            p.support = s;
          },
          "points"_a, "weights"_a = std::vector<double>{}, "Support points (object frame) with weights (default equal).")
      .def_property(
          "response", [](const PushParams& p) { return p.response == ContactResponse::Sequential ? "sequential" : "penalty"; },
          [](PushParams& p, const std::string& s) {
            if (s == "sequential") p.response = ContactResponse::Sequential;
            else if (s == "penalty") p.response = ContactResponse::Penalty;
            else throw InputError("", "/response", "response is 'sequential' or 'penalty'");
          });

  pyb::class_<PushEnvironment>(m, "PushEnvironment",
                               "The pushed object (object frame, centred on its area centroid) among obstacles "
                               "(table frame) inside the workspace.")
      .def(pyb::init([](pyb::object object, pyb::list obstacles, std::array<double, 4> ws) {
             PushEnvironment env;
             if (pyb::isinstance<pyb::str>(object)) env.object = loadShape(object.cast<std::string>());
             else env.object = centredOnCentroid(polygonArg(object, "/object"));
             for (size_t i = 0; i < obstacles.size(); ++i) {
               Obstacle o;
               o.id = "obstacle-" + std::to_string(i);
               o.polygon = polygonArg(obstacles[i], "/obstacles/" + std::to_string(i));
               env.obstacles.push_back(o);
             }
             env.workspace = Box2{ws[0], ws[1], ws[2], ws[3]};
             return env;
           }),
           "object"_a, "obstacles"_a = pyb::list(), "workspace"_a = std::array<double, 4>{0, 0, 0.4572, 0.4572},
           "object: a library shape id ('l-shape') or [[x, y], …] / {'outer': …, 'holes': …}; obstacles: polygons "
           "in the table frame; workspace: (xmin, ymin, xmax, ymax).")
      .def_property_readonly("object", [](const PushEnvironment& e) { return toPython(polygonToJson(e.object)); })
      .def_property_readonly("obstacles", [](const PushEnvironment& e) {
        pyb::list l;
        for (const Obstacle& o : e.obstacles) l.append(toPython(polygonToJson(o.polygon)));
        return l;
      })
      .def_property_readonly("workspace", [](const PushEnvironment& e) {
        return pyb::make_tuple(e.workspace.xmin, e.workspace.ymin, e.workspace.xmax, e.workspace.ymax);
      });

  pyb::class_<std::mt19937_64>(m, "Random", "The random stream of the 'random3' support model.")
      .def(pyb::init<uint64_t>(), "seed"_a = 1);

  pyb::class_<PushResult>(m, "PushResult", "What one push did (core/push/push.h PushResult).")
      .def_readonly("before", &PushResult::before)
      .def_readonly("after", &PushResult::after)
      .def_readonly("contact", &PushResult::contact)
      .def_readonly("slipped_off", &PushResult::slipped_off)
      .def_property_readonly("mode", [](const PushResult& r) { return contactModeName(r.mode); })
      .def_readonly("pusher_travel", &PushResult::pusher_travel)
      .def_readonly("jammed", &PushResult::jammed)
      .def_readonly("start_inside", &PushResult::start_inside)
      .def_readonly("stalled", &PushResult::stalled)
      .def_readonly("corner_turns", &PushResult::corner_turns)
      .def_property_readonly("collisions", [](const PushResult& r) {
        pyb::list l;
        for (const CollisionContact& c : r.collisions)
          l.append(pyb::dict("obstacle"_a = c.obstacle_id, "point"_a = pyb::make_tuple(c.point.x, c.point.y),
                             "type"_a = std::string(1, c.type), "vertex"_a = c.vertex, "edge"_a = c.edge));
        return l;
      })
      .def_property_readonly("steps", [](const PushResult& r) {
        pyb::list l;
        for (const PushStep& s : r.steps)
          l.append(pyb::make_tuple(s.pose, pyb::make_tuple(s.pusher.x, s.pusher.y), contactModeName(s.mode)));
        return l;
      }, "(pose, pusher (x, y), mode) per integration step, with record_steps=True");

  m.def(
      "simulate_push",
      [](const PushEnvironment& env, const Pose2& pose, const PushAction& action, const PushParams& params,
         std::mt19937_64* rng, bool record_steps) {
        return simulatePush(env, pose, action, params, rng ? *rng : defaultRng(), record_steps);
      },
      "env"_a, "pose"_a, "action"_a, "params"_a = PushParams(), "rng"_a = nullptr, "record_steps"_a = false,
      "Simulates one quasi-static push of env's object at pose (core/push/push.h simulatePush).");

  m.def(
      "replay_push",
      [](const std::string& path, std::optional<double> mu_contact, const std::string& support,
         std::optional<double> support_radius_factor, std::optional<double> pusher_radius) -> pyb::object {
        ReplayOptions opt;
        if (mu_contact) opt.mu_contact = *mu_contact;
        if (support_radius_factor) opt.support_radius_factor = *support_radius_factor;
        if (pusher_radius) opt.pusher_radius = *pusher_radius;
        if (support == "triangle") opt.support = ReplaySupport::Triangle;
        else if (support == "hull") opt.support = ReplaySupport::Hull;
        else throw InputError("", "/support", "support is 'triangle' or 'hull'");
        std::error_code ec;
        if (!std::filesystem::is_directory(path, ec)) {
          ReplayResult r;
          {
            pyb::gil_scoped_release nogil;
            r = replayPush(readPushRecord(path), opt);
          }
          return replayDict(r);
        }
        std::vector<ReplayResult> rs;
        {
          pyb::gil_scoped_release nogil;
          for (const std::string& f : listPushRecords(path)) rs.push_back(replayPush(readPushRecord(f), opt));
        }
        pyb::list l;
        for (const ReplayResult& r : rs) l.append(replayDict(r));
        return std::move(l);
      },
      "path"_a, "mu_contact"_a = pyb::none(), "support"_a = "triangle", "support_radius_factor"_a = pyb::none(),
      "pusher_radius"_a = pyb::none(),
      "Replays a recorded real push (MIT push dataset JSON) through the simulator, as `lcnp replay-push`: a dict "
      "for a file, a list of dicts for a folder. Defaults: the calibrated μ_c and triangle support.");
}

} // namespace lcnp::py

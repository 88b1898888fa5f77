// The experiment list: one entry per thesis experiment, in the order.
#include "core/experiment/exp_common.h"

#include "core/util/files.h"

#include <filesystem>

namespace lcnp {

const std::vector<Experiment>& experiments() {
  static const std::vector<Experiment> list = {
      {"free-space", "Free-space controller", "§4.2.2, Fig. 4-14",
       "the free-space controller moves the L-shape from (40, 40, 0.8) and (40, 40, 1.57) to (0, 0, 0) "
       "(cm, rad) along smooth trails",
       exp::freeSpaceController},
      {"sampling", "Sampling parameters k and l", "§4.2.2, Figs. 4-12, 4-13",
       "mean pushes and pusher distance drop as k and l grow; the metrics chose k = 4, l = 5, a table of 120 "
       "actions for the L-shape",
       exp::samplingParameters},
      {"lcnp-vs-free-space", "LCNP vs the free-space controller", "§4.2.5",
       "the free-space controller alone gets stuck and limit-cycles near obstacles; LCNP solves the tasks",
       exp::lcnpVsFreeSpace},
      {"new-contexts", "New contexts vs wall number", "§4.2.6, Fig. 4-32",
       "after about three walls no new contexts are met (controllers f0-f37, then none new)", exp::newContexts},
      {"improve", "Path improvement around trouble spots", "§4.2.7, Figs. 4-35, 4-36",
       "verifying the path and replanning around its trouble segments changes the path near the gap; it does "
       "not always converge in tight places",
       exp::pathImprovement},
      {"peg-in-hole", "Planar peg-in-hole by pushing", "§5.4, Figs. 5-10, 5-11",
       "the peg is pushed into the hole; the segments near the entry are the hardest", exp::pegInHole},
      {"point-robot", "Chapter 1 point robot: local controllers vs the plain map", "§1.2, Fig. 1-17",
       "with a position sensing error eight times the hole's width and a random context error, the local "
       "controllers around a two-segment nominal path bring the point robot into the hole",
       exp::pointRobot},
      {"ambiguity", "Ambiguous contexts and knowledge-set estimation", "§1.2.4, §6.3 eq. 6.7",
       "when the context is ambiguous one of the possible controllers is chosen at random; a knowledge set "
       "(forward projection intersected with the sensor interpretation) bounds where the state can be",
       exp::ambiguousContexts},
      {"car-kdelta", "Car: sequence length k and reversals R_max", "§3.3.2 Fig. 3-11, §4.3.1 Fig. 4-39",
       "backchaining with longer action sequences gives smoother paths; R_max decides which paths set k and delta",
       exp::carKDelta},
      {"accessibility", "Accessibility of adjacent cells in path improvement", "§4.2.7, Fig. 4-33",
       "in the pushing domain adjacent cells were always accessible with T <= 10 pushes (small-time local "
       "controllability, Lynch and Mason), so local controllers with state do not add power",
       exp::accessibilityStudy},
      {"contexts-bound", "Contexts met against the O(2^{n/2}) bound", "§4.2.6",
       "the number of local contexts met rarely exceeded O(2^{n/2}) of the 2^{2n} possible", exp::contextsBound},
      {"forward-chaining", "Forward chaining with a simulator-based ExpandAndCheck", "§3.3.1, §4.2.7",
       "in the pushing domain, using the local controllers in the planner to generate successive states buys no "
       "additional power",
       exp::forwardChaining},
      {"sensor-resolution", "Path features below the sensor resolution", "§3.4, Fig. 3-13",
       "turns and intermediate points of the nominal path, and geometry, below the sensor resolution make the "
       "trajectory controller believe it passed waypoints it has not; they can be checked geometrically",
       exp::sensorResolution},
      {"hardware", "§5.4 on the virtual rig with vision in the loop", "§5.4, Figs. 5-7 to 5-10",
       "translations and rotations were quite easy with vision sensing, sliding along a wall worked smoothly, pushing "
       "between objects worked but met more controllers than the simulator (5 mm pixels), and 3 of 10 peg-in-hole "
       "attempts were stopped after 100 failed pushes",
       exp::hardwareRuns},
      {"deform-multigrid", "Path deformation and multigrid about trouble segments", "§4.2.7, ways 3 and 4",
       "the trouble spots can also be fed back by deforming the path locally about them or by planning on a "
       "finer grid around them (proposed, not implemented in the thesis)",
       exp::localPathImprovement},
      {"car-parking", "Car parking over the car scenes: holonomic path, plain controller, tracked k-delta path",
       "§4.3, Figs. 4-38, 4-40 to 4-42",
       "the simple-minded local controller thrashes on the holonomic path; running the local controllers inside the "
       "planner gives feasible parking paths, turns included",
       exp::carParking},
  };
  return list;
}

const Experiment* findExperiment(const std::string& name) {
  for (const Experiment& e : experiments())
    if (e.name == name) return &e;
  return nullptr;
}

ExperimentResult runExperiment(const Experiment& e, const ExperimentOptions& opt) {
  ExperimentResult r = e.run(opt);
  r.name = e.name;
  if (!opt.out_dir.empty()) {
    std::filesystem::create_directories(opt.out_dir);
    const std::string path = opt.out_dir + "/result.json";
    r.files.push_back(path);
    nlohmann::json j = {{"name", e.name},       {"title", e.title},   {"thesis", e.thesis}, {"claim", e.claim},
                        {"headline", r.headline}, {"figures", r.figures}, {"files", r.files}, {"quick", opt.quick},
                        {"profile", opt.profile}};
    nlohmann::json rows = nlohmann::json::array();
    for (const ThesisRow& row : r.rows)
      rows.push_back({{"figure", row.figure}, {"quantity", row.quantity}, {"thesis", row.thesis},
                      {"ours", row.ours},     {"seeds", row.seeds},       {"note", row.note}});
    j["rows"] = rows;
    writeFileAtomic(path, j.dump(2) + "\n");
  }
  return r;
}

} // namespace lcnp

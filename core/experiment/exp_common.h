#pragma once
// Helpers shared by the experiments (not part of the public API): plot series for scenes, traces
// and outlines, and the experiment functions the registry lists.
#include "core/experiment/batch.h"
#include "core/experiment/experiment.h"
#include "core/experiment/plot.h"
#include "core/scene/scene.h"

#include <string>
#include <vector>

namespace lcnp::exp {

/// The obstacles (filled, gray) and the workspace border of a scene, in `unit` (1 = metres, 100 = cm).
std::vector<PlotSeries> sceneSeries(const Scene& s, double unit = 1.0);
/// The object's outline at a pose.
PlotSeries outlineAt(const Polygon& objectLocal, const Pose2& pose, const std::string& name, Rgb3 rgb, double unit = 1.0);
/// The x–y trace of a trail.
PlotSeries trailSeries(const std::vector<Pose2>& trail, const std::string& name, double unit = 1.0);
/// out_dir + "/" + base when out_dir is set, creating the folder; "" otherwise.
std::string outBase(const ExperimentOptions& o, const std::string& base);
/// Writes the plot when out_dir is set and appends the files to `files`.
void savePlot(const ExperimentOptions& o, const Plot& p, const std::string& base, std::vector<std::string>& files);
void say(const ExperimentOptions& o, const std::string& line);
int seedsOr(const ExperimentOptions& o, int def, int quick_def);

/// A deterministic sample of the task library: in each scene (every library environment when
/// `scenes` is empty), the first `per_label` tasks of each label in file order (the hand-placed
/// tasks come first). Pairs of (scene, task id), scenes in order.
std::vector<std::pair<std::string, std::string>> librarySample(int per_label, std::vector<std::string> scenes = {});
/// The combinations of `spec` for the sampled tasks only; sets spec.scenes to the sample's scenes.
std::vector<BatchCombo> sampleCombos(BatchSpec& spec, const std::vector<std::pair<std::string, std::string>>& sample);
/// The ThesisRow note of an experiment the parameter profile cannot change: "the same under every
/// profile: <why>".
std::string sameUnderEveryProfile(const std::string& why);
/// `note` followed by the profile note (either may be empty).
std::string withNote(const std::string& note, const std::string& more);

/// The wall-sequence scene continued to `walls` walls, one task past each (experiment 4).
Scene wallSequenceScene(int walls);

ExperimentResult freeSpaceController(const ExperimentOptions& o);  // 1. §4.2.2, Fig. 4-14
ExperimentResult samplingParameters(const ExperimentOptions& o);   // 2. Figs. 4-12, 4-13
ExperimentResult lcnpVsFreeSpace(const ExperimentOptions& o);      // 3. §4.2.5
ExperimentResult newContexts(const ExperimentOptions& o);          // 4. §4.2.6, Fig. 4-32
ExperimentResult pathImprovement(const ExperimentOptions& o);      // 5. §4.2.7, Figs. 4-35, 4-36
ExperimentResult pegInHole(const ExperimentOptions& o);            // 6. §5.4, Figs. 5-10, 5-11
// The mechanisms of issue #16 (one file each: exp_point.cpp, exp_ambiguity.cpp, exp_car_kdelta.cpp, …)
ExperimentResult pointRobot(const ExperimentOptions& o);           // §1.2, Fig. 1-17
ExperimentResult ambiguousContexts(const ExperimentOptions& o);    // §1.2.4, eq. 6.7
ExperimentResult carKDelta(const ExperimentOptions& o);            // §3.3.2 Fig. 3-11, §4.3.1 Fig. 4-39
ExperimentResult accessibilityStudy(const ExperimentOptions& o);   // §4.2.7, Fig. 4-33
ExperimentResult contextsBound(const ExperimentOptions& o);        // §4.2.6, the O(2^{n/2}) contexts
ExperimentResult forwardChaining(const ExperimentOptions& o);      // §3.3.1 with the simulator
ExperimentResult sensorResolution(const ExperimentOptions& o);     // §3.4, Fig. 3-13
ExperimentResult hardwareRuns(const ExperimentOptions& o);         // §5.4 on the virtual rig, vision in the loop
ExperimentResult localPathImprovement(const ExperimentOptions& o); // §4.2.7 ways 3 and 4
ExperimentResult carParking(const ExperimentOptions& o);           // §4.3, Figs. 4-38, 4-40 to 4-42

} // namespace lcnp::exp

#pragma once
// The point robot's traces over its scene (Fig. 1-17), for the experiment and `lcnp point`.
#include "core/experiment/plot.h"
#include "core/point/point_domain.h"

#include <string>
#include <vector>

namespace lcnp {

/// The floor with the hole, the start's uncertainty circle and one line per run's true trail.
Plot pointTracePlot(const PointScene& scene, const std::vector<PointRun>& runs, const std::string& title);
/// The traces plot's title for a method.
std::string pointTraceTitle(PointMethod m);

} // namespace lcnp

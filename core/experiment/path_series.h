#pragma once
// A planned path's waypoints as an x–y plot series (the improvement experiments' path plots).
#include "core/experiment/plot.h"
#include "core/plan/planner.h"

#include <string>

namespace lcnp::exp {

inline PlotSeries pathSeries(const PlannedPath& p, const std::string& name, Rgb3 rgb) {
  PlotSeries s;
  s.name = name;
  s.rgb = rgb;
  s.style = SeriesStyle::LineMarkers;
  for (const Pose2& w : p.waypoints) s.x.push_back(w.x), s.y.push_back(w.y);
  return s;
}

} // namespace lcnp::exp

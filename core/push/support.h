#pragma once
// Support distributions of a pushed object (§4.2.1): where its weight rests on the table.
// Points are in the object frame (area centroid at the origin); weights are the normal forces,
// normalised to sum to 1 (one unit of m·g).
#include "core/geom/polygon.h"
#include "core/scene/scene.h"

#include <random>
#include <string>
#include <vector>

namespace lcnp {

struct SupportSet {
  std::vector<Vec2> points;
  std::vector<double> weights;
};

/// Normal forces at `points` whose resultant acts at `centre` (eq. 4.2 for three points, eq. 4.3 with the
/// pseudo-inverse for more): the minimum-norm solution of Σf = 1, Σ f p = centre.
std::vector<double> supportForces(const std::vector<Vec2>& points, Vec2 centre);

/// Uniform pressure modelled at the convex-hull vertices of the outer loop (eq. 4.3). A negative
/// pseudo-inverse force (possible on very skewed hulls) is clamped to zero and the rest renormalised.
SupportSet hullSupport(const Polygon& poly);

/// The randomly varying 3-point distribution of eq. 4.2: three points on a circle of radius
/// < d_max about the reference point whose triangle contains it; redrawn at each call.
SupportSet random3Support(const Polygon& poly, std::mt19937_64& rng);

/// Three equal points on an equilateral triangle at the outline's radius of gyration about the
/// centroid, one vertex on the object's +y axis (the model calibrated on the MIT pushes, see
/// core/push/calibration.h).
SupportSet gyrationTriangleSupport(const Polygon& poly);

/// Explicit points and weights (weights empty → equal); weights normalised. Throws InputError when
/// they differ in length, are negative or sum to zero.
SupportSet explicitSupport(const std::vector<Vec2>& points, const std::vector<double>& weights);

/// The support set a model describes (Random3 draws from rng).
/// Reads a support FILE {"points": [[x, y], ...], "weights": [...]} (object frame) as a Points model;
/// InputError names the file, the JSON path and the reason.
SupportModel readSupportFile(const std::string& path);
/// The same from the file's text (`path` names it in messages).
SupportModel parseSupportText(const std::string& text, const std::string& path);

SupportSet makeSupport(const Polygon& poly, const SupportModel& model, std::mt19937_64& rng);

/// Radius of gyration of the polygon's area about its centroid (with holes).
double radiusOfGyration(const Polygon& poly);

} // namespace lcnp

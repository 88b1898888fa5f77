#pragma once
// "Do any two of these segments meet?" in O(n log n): the Shamos–Hoey sweep. A vertical line moves
// left to right (ties broken by y, as if slightly tilted) holding the segments it crosses ordered
// bottom to top; a meeting pair is neighbours in that order at some moment before the sweep passes
// their leftmost common point, so only neighbours are tested. Used by the polygon validity checks.
#include "core/geom/vec2.h"

#include <cstddef>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

namespace lcnp {

struct Segment2 {
  Vec2 a, b;
};

/// Whether segments i and j count as meeting (e.g. closed-segment intersection, except adjacent
/// polygon edges, which always share their common vertex).
using SegmentsMeet = std::function<bool(size_t i, size_t j)>;

/// Some pair (i < j) of segments that meet, or nothing. Assumes no zero-length segment, and that
/// pairs excused by `meet` touch only at an endpoint they share.
std::optional<std::pair<size_t, size_t>> findMeetingPair(const std::vector<Segment2>& segs, const SegmentsMeet& meet);

} // namespace lcnp

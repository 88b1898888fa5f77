#include "core/view/palette.h"

#include <algorithm>

namespace lcnp {
namespace {

struct Entry {
  const char* name;
  Rgba colour;
};

// chosen to stay apart from each other on the light table and the white free space
constexpr Entry kEntries[] = {
    {"table", {0.96f, 0.95f, 0.91f, 1.0f}},
    {"inch-grid", {0.80f, 0.79f, 0.74f, 1.0f}},
    {"workspace", {0.20f, 0.20f, 0.22f, 1.0f}},
    {"obstacle", {0.30f, 0.38f, 0.52f, 1.0f}},
    {"object", {0.93f, 0.55f, 0.13f, 1.0f}},
    {"selected-object", {1.00f, 0.80f, 0.10f, 1.0f}},
    {"start-ghost", {0.20f, 0.65f, 0.30f, 0.45f}},
    {"goal-ghost", {0.55f, 0.30f, 0.80f, 0.45f}},
    {"path", {0.85f, 0.10f, 0.45f, 1.0f}},
    {"waypoint", {0.60f, 0.05f, 0.30f, 1.0f}},
    {"free-cell", {1.00f, 1.00f, 1.00f, 1.0f}},
    {"occupied-cell", {0.36f, 0.42f, 0.55f, 1.0f}},
    {"c-obstacle-boundary", {0.85f, 0.12f, 0.12f, 1.0f}},
    {"current-cell", {1.00f, 0.85f, 0.00f, 1.0f}},
    {"neighbour-free", {0.10f, 0.75f, 0.30f, 1.0f}},
    {"neighbour-occupied", {0.90f, 0.20f, 0.15f, 1.0f}},
    {"facet", {0.45f, 0.60f, 0.85f, 1.0f}},
    {"slice-plane", {1.00f, 0.85f, 0.20f, 0.30f}},
    {"true-pose", {0.93f, 0.55f, 0.13f, 1.0f}},
    {"sensed-pose", {0.10f, 0.55f, 0.85f, 0.8f}},
    {"sensing-ball", {0.10f, 0.55f, 0.85f, 0.25f}},
    {"trail", {0.55f, 0.35f, 0.15f, 0.7f}},
    {"push", {0.05f, 0.05f, 0.05f, 1.0f}},
    {"target", {0.85f, 0.10f, 0.45f, 1.0f}},
};
static_assert(sizeof(kEntries) / sizeof(kEntries[0]) == size_t(Role::Count), "one entry per role");

} // namespace

// legend labels, in Role order
constexpr const char* kLabels[] = {
    "table",          "inch grid",          "workspace",      "obstacle",       "pushed object",
    "selected",       "start",              "goal",           "nominal path",   "waypoint",
    "free cell",      "occupied cell",      "exact C-obstacle boundary",        "current cell",
    "free neighbour", "occupied neighbour", "C-obstacle facet", "θ slice plane", "true pose",
    "sensed pose",    "sensing error",      "trail",          "pusher and push", "target waypoint",
};
static_assert(sizeof(kLabels) / sizeof(kLabels[0]) == size_t(Role::Count), "one label per role");

const char* roleName(Role r) { return r < Role::Count ? kEntries[size_t(r)].name : "unknown"; }
const char* roleLabel(Role r) { return r < Role::Count ? kLabels[size_t(r)] : "unknown"; }
Rgba roleColour(Role r) { return r < Role::Count ? kEntries[size_t(r)].colour : Rgba{1, 0, 1, 1}; }

uint32_t packRgba(Rgba c, float alpha) {
  auto b = [](float v) { return uint32_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
  return b(c.r) | (b(c.g) << 8) | (b(c.b) << 16) | (b(c.a * alpha) << 24);
}

} // namespace lcnp

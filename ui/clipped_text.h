// A general check for text cut at a window's edge: after ImGui::Render(), every glyph quad (a vertex
// textured from the font atlas's glyphs, not its white pixel or baked lines) that reaches past the
// clip rectangle it is drawn with, or that ImGui trimmed to a widget's own clip rectangle (its UVs
// cover less than the glyph's), is text the user sees only in part. Run only for a scripted
// screenshot's geometry sidecar (tests/ui/test_studio_readable.cpp), so it costs nothing otherwise.
#pragma once

#include <nlohmann/json.hpp>

struct ImDrawData;

namespace lcnp::ui {

/// The clipped glyph runs of the frame: [{window, rect: [x0, y0, x1, y1], clip: [...]}], one per
/// draw command with a cut glyph (the rect spans its cut glyphs).
nlohmann::json clippedText(const ImDrawData* data);

} // namespace lcnp::ui

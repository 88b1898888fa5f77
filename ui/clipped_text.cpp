#include "ui/clipped_text.h"

#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace lcnp::ui {

namespace {

// The atlas regions that are not glyphs: the white pixel's neighbourhood and the baked AA lines.
bool isGlyphUv(ImFontAtlas* atlas, ImVec2 uv) {
  const ImVec2 w = atlas->TexUvWhitePixel;
  if (std::abs(uv.x - w.x) < 1e-6f && std::abs(uv.y - w.y) < 1e-6f) return false;
  for (int id : {atlas->PackIdLines, atlas->PackIdMouseCursors}) {
    if (id < 0) continue;
    const ImFontAtlasCustomRect* r = atlas->GetCustomRectByIndex(id);
    const float u0 = (r->X - 1) * atlas->TexUvScale.x, v0 = (r->Y - 1) * atlas->TexUvScale.y;
    const float u1 = (r->X + r->Width + 1) * atlas->TexUvScale.x, v1 = (r->Y + r->Height + 1) * atlas->TexUvScale.y;
    if (uv.x >= u0 && uv.x <= u1 && uv.y >= v0 && uv.y <= v1) return false;
  }
  return true;
}

// A glyph quad cut by a widget's own clip rectangle (a button, combo or input too narrow for its
// text: ImGui trims the quad and its UVs on the CPU) covers less of the atlas than its glyph does.
bool trimmedGlyph(const ImFont* font, const ImDrawVert& a, const ImDrawVert& c) {
  constexpr float e = 1e-5f;
  for (const ImFontGlyph& g : font->Glyphs)
    if (a.uv.x >= g.U0 - e && c.uv.x <= g.U1 + e && a.uv.y >= g.V0 - e && c.uv.y <= g.V1 + e)
      return a.uv.x > g.U0 + e || c.uv.x < g.U1 - e || a.uv.y > g.V0 + e || c.uv.y < g.V1 - e;
  return false;
}

ImGuiWindow* ownerOf(const ImDrawList* list) {
  for (ImGuiWindow* w : GImGui->Windows)
    if (w->DrawList == list) return w;
  return nullptr;
}

} // namespace

nlohmann::json clippedText(const ImDrawData* data) {
  nlohmann::json out = nlohmann::json::array();
  if (!data) return out;
  ImFontAtlas* atlas = ImGui::GetIO().Fonts;
  constexpr float kSlack = 0.5f;  // sub-pixel overhang of an anti-aliased glyph's quad is not a cut
  for (int n = 0; n < data->CmdListsCount; ++n) {
    const ImDrawList* list = data->CmdLists[n];
    for (const ImDrawCmd& cmd : list->CmdBuffer) {
      if (cmd.UserCallback || cmd.TextureId != atlas->TexID) continue;
      const ImVec4 c = cmd.ClipRect;
      float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
      // a line half out of a window that scrolls vertically is scrolled, not cut: the user scrolls to it
      ImGuiWindow* w = ownerOf(list);
      const bool scrolls = w && w->ScrollMax.y > 0;
      bool cut = false;
      for (unsigned i = 0; i < cmd.ElemCount; ++i) {
        const ImDrawVert& v = list->VtxBuffer[cmd.VtxOffset + list->IdxBuffer[cmd.IdxOffset + i]];
        if (!isGlyphUv(atlas, v.uv)) continue;
        const bool out_x = v.pos.x < c.x - kSlack || v.pos.x > c.z + kSlack;
        const bool out_y = v.pos.y < c.y - kSlack || v.pos.y > c.w + kSlack;
        if (out_x || (out_y && !scrolls)) {
          cut = true;
          x0 = std::min(x0, v.pos.x), y0 = std::min(y0, v.pos.y), x1 = std::max(x1, v.pos.x), y1 = std::max(y1, v.pos.y);
        }
      }
      // the quads of PrimRectUV: 4 vertices, 6 indices (0 1 2, 0 2 3); vertex 0 top-left, 2 bottom-right
      for (unsigned i = 0; !cut && i + 5 < cmd.ElemCount; i += 6) {
        const ImDrawIdx* idx = &list->IdxBuffer[cmd.IdxOffset + i];
        const ImDrawVert& a = list->VtxBuffer[cmd.VtxOffset + idx[0]];
        const ImDrawVert& c2 = list->VtxBuffer[cmd.VtxOffset + idx[2]];
        if (idx[3] != idx[0] || idx[4] != idx[2] || !isGlyphUv(atlas, a.uv)) continue;
        if (trimmedGlyph(ImGui::GetFont(), a, c2)) {
          cut = true;
          x0 = a.pos.x, y0 = a.pos.y, x1 = c2.pos.x, y1 = c2.pos.y;
        }
      }
      if (cut) out.push_back({{"window", w ? w->Name : (list->_OwnerName ? list->_OwnerName : "")}, {"rect", {x0, y0, x1, y1}}, {"clip", {c.x, c.y, c.z, c.w}}});
    }
  }
  return out;
}

} // namespace lcnp::ui

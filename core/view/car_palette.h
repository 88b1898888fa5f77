#pragma once
// The car view's colours (straight alpha), beside the shared roles of core/view/palette.h
// (obstacles, start and goal ghosts): one set for the studio and the browser, which reads them from
// web/static/palette.json (generated from here, see webPaletteJson). GUI and browser tests look
// for them in screenshots.
#include "core/view/palette.h"

namespace lcnp::carpal {

inline constexpr Rgba kGround{0.23f, 0.24f, 0.27f, 1};      // the workspace (asphalt)
inline constexpr Rgba kGrid{1.00f, 1.00f, 1.00f, 0.055f};   // the 1 m grid, faint
inline constexpr Rgba kForward{0.25f, 0.62f, 1.00f, 1};     // path driven forwards
inline constexpr Rgba kBackward{1.00f, 0.55f, 0.12f, 1};    // path driven backwards
inline constexpr Rgba kReversal{0.95f, 0.25f, 0.85f, 1};    // where v changes sign
inline constexpr Rgba kTrack{1.00f, 0.90f, 0.20f, 1};       // the tracked run under noise
inline constexpr Rgba kTrackedCar{1.00f, 0.90f, 0.20f, 0.50f};
inline constexpr Rgba kReplanned{0.20f, 0.95f, 0.55f, 0.90f};  // paths planned anew where tracking stalled
inline constexpr Rgba kHolonomic{0.85f, 0.85f, 0.90f, 0.75f};
inline constexpr Rgba kPlain{0.95f, 0.30f, 0.30f, 0.55f};   // the plain controller's thrashing
inline constexpr Rgba kTolerance{0.95f, 0.95f, 0.95f, 0.8f}; // the goal set

} // namespace lcnp::carpal

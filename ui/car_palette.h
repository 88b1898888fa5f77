#pragma once
// The car view's colours live in core/view/car_palette.h (shared with the browser).
#include "core/view/car_palette.h"

namespace lcnp::ui {
namespace carpal = lcnp::carpal;
}

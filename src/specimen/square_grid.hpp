#pragma once

#include "specimen/tessellation.hpp"

namespace thermodem::specimen {

/// nx × ny square cells of side `cell_size` (m), lower-left corner at `origin`.
Tessellation square_grid(int nx, int ny, double cell_size, const Vec2& origin = Vec2::Zero());

} // namespace thermodem::specimen

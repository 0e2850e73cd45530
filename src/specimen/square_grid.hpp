#pragma once

#include "specimen/tessellation.hpp"
#include "specimen/tessellation3d.hpp"

namespace thermodem::specimen {

/// nx × ny square cells of side `cell_size` (m), lower-left corner at `origin`.
Tessellation square_grid(int nx, int ny, double cell_size, const Vec2& origin = Vec2::Zero());

/// nx × ny × nz cubic cells of side `cell_size` (m), lowest corner at `origin`, x fastest;
/// faces shared by neighbouring cubes are linked (link_faces_by_nodes).
Tessellation3D cubic_grid(int nx, int ny, int nz, double cell_size,
                          const Vec3& origin = Vec3::Zero());

} // namespace thermodem::specimen

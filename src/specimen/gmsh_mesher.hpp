// Triangle meshes of specimen outlines generated with gmsh's C++ API, and import of a user's
// 2D gmsh .msh file (3-node triangles and 4-node quadrangles, physical groups kept).
#pragma once

#include "specimen/tessellation.hpp"

#include <string>

namespace thermodem::specimen {

/// Rectangle [0, width] × [0, height] (m) meshed with triangles of target size (m).
Tessellation mesh_rectangle(double width, double height, double element_size);
/// Disc of the given radius centred at the origin.
Tessellation mesh_disc(double radius, double element_size);
/// Square of side `side` centred at the origin with a central circular hole.
Tessellation mesh_square_with_hole(double side, double hole_radius, double element_size);
/// Reads the 2D elements of a gmsh .msh file (any version gmsh reads). Throws InputError for a
/// missing or unreadable file, a file without triangles/quads, non-planar nodes or elements of
/// other kinds (higher order).
Tessellation read_msh(const std::string& path);

} // namespace thermodem::specimen

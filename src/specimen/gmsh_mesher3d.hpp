// Tetrahedral meshes of 3D specimens generated with gmsh's C++ API (OpenCASCADE solids), and
// import of a user's 3D gmsh .msh file (4-node tetrahedra and 8-node hexahedra, physical
// volumes kept as groups). The shapes and their coordinates are those of voronoi3d.hpp.
//
// A curved surface is meshed by triangles with their nodes on it, so the mesh is the solid
// with chords for arcs: a cylinder's mesh is inside it, a borehole's mesh inside the hole
// (the solid a little larger), each by less than (h/R)²/4 of the volume for edges ≤ h.
#pragma once

#include "specimen/tessellation3d.hpp"

#include <string>

namespace thermodem::specimen {

/// [0, a] × [0, b] × [0, c] meshed with tetrahedra of target size h (m).
Tessellation3D mesh_box3d(double a, double b, double c, double element_size);
/// A cylinder of radius R along z, z in [0, H].
Tessellation3D mesh_cylinder3d(double radius, double height, double element_size);
/// A Brazilian disc: the cylinder of radius R and thickness t, z in [0, t].
Tessellation3D mesh_disc3d(double radius, double thickness, double element_size);
/// [−a/2, a/2] × [−b/2, b/2] × [0, c] with a borehole of radius r along the z axis.
Tessellation3D mesh_box_with_borehole3d(double a, double b, double c, double hole_radius,
                                        double element_size);
/// The cylinder of mesh_cylinder3d with a borehole of radius r along its axis.
Tessellation3D mesh_cylinder_with_borehole3d(double radius, double height, double hole_radius,
                                             double element_size);

/// Reads the 3D elements of a gmsh .msh file (any version gmsh reads; lower-dimensional
/// elements are ignored), faces shared by node triples/quads. Throws InputError naming the
/// file for a missing or unreadable file, a file without 3D elements, elements other than
/// first-order tetrahedra and hexahedra, inverted or degenerate elements, hexahedra with
/// non-planar faces (beyond 1e-9 of the element's size) or non-convex ones.
Tessellation3D read_msh3d(const std::string& path);

} // namespace thermodem::specimen

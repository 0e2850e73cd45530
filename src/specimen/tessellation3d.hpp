// A spatial tessellation: convex polyhedral cells, each with the cell across each of its faces,
// optionally tagged with a mesh physical volume. It is the common input of the 3D specimen
// generators (Voronoi diagrams, gmsh tetrahedral meshes, user .msh files); cells that share a
// face become bonded grains.
//
// Each cell is its own geometry::ConvexPolyhedron (vertices and outward counter-clockwise
// face loops): the Voronoi vertices of two cells agree only to rounding, so there are no shared
// nodes. Which faces are shared is therefore not found geometrically but recorded by the
// generator in `face_neighbor` (voro++'s neighbour list for Voronoi cells, shared node triples
// or quads for meshes: `link_faces_by_nodes`), and `shared_faces` checks that the two cells'
// faces coincide.
#pragma once

#include "geometry/sphero_polyhedron.hpp"

#include <string>
#include <vector>

namespace thermodem::specimen {

/// `face_neighbor` values of faces without a cell on the other side.
inline constexpr int kOuterBoundary = -1; ///< the specimen's outer surface
inline constexpr int kHoleBoundary = -2;  ///< the wall of a borehole

struct Tessellation3D {
    std::vector<geometry::ConvexPolyhedron> cells;
    /// Per cell, per face (in the order of cells[c].faces): the cell across that face, or
    /// kOuterBoundary / kHoleBoundary.
    std::vector<std::vector<int>> face_neighbor;
    std::vector<int> cell_group;     ///< physical volume index per cell, -1 when none
    std::vector<std::string> groups; ///< physical volume names
    std::string source;              ///< where the tessellation came from (for messages)

    int cell_count() const { return static_cast<int>(cells.size()); }
    /// Appends a cell; its faces' neighbours start as kOuterBoundary.
    void add_cell(geometry::ConvexPolyhedron cell, int group = -1);
};

/// A face shared by two cells (cell_a < cell_b): face_a of cell_a and face_b of cell_b; its
/// normal is geometry::face_normal's.
struct SharedFace3D {
    int cell_a;
    int cell_b;
    int face_a;
    int face_b;
    std::vector<Vec3> polygon; ///< the face's vertices, counter-clockwise seen from a's outside
    Vec3 normal;               ///< unit normal from a to b
    double area;               ///< m²
    Vec3 centroid;             ///< m
};

/// All faces shared by two cells, each once, sorted by (cell_a, cell_b). Throws InputError
/// when the neighbours are not mutual (a face of a names b but no face of b names a, unless
/// that face has no area: a degenerate Voronoi vertex split in one cell only), when two cells
/// share more than one face, or when the two faces do not coincide (a vertex of one farther
/// than 1e-6 of the cells' size from every vertex of the other).
std::vector<SharedFace3D> shared_faces(const Tessellation3D& tess);

/// The vertices of face f of p, in the face's order.
std::vector<Vec3> face_polygon(const geometry::ConvexPolyhedron& p, int f);

/// How far two polygons are from coinciding: the largest distance from a vertex of either to
/// the nearest vertex of the other (0 for the same vertices in any order). shared_faces refuses
/// a pair of faces with a gap over 1e-6 of the cells' size.
double polygon_gap(const std::vector<Vec3>& a, const std::vector<Vec3>& b);

/// Sets `face_neighbor` of a mesh: faces of two cells with the same global nodes are shared.
/// cell_nodes[c][v] is the global node of vertex v of cells[c]. Throws InputError naming the
/// nodes when a face belongs to more than two cells (overlapping elements).
void link_faces_by_nodes(Tessellation3D& tess, const std::vector<std::vector<int>>& cell_nodes);

} // namespace thermodem::specimen

// Convex sphero-polygons: a convex core polygon ⊕ a disc of radius r (the sweep radius).
//
// A tessellation cell becomes a grain by eroding it: every edge moves inward by r, which
// leaves the core; the sphero-polygon core ⊕ disc(r) is the cell with rounded corners, so two
// cells that shared an edge give grains whose cores are exactly r_i + r_j apart (just touching).
#pragma once

#include "common/vec.hpp"

#include <string>
#include <vector>

namespace thermodem::geometry {

/// Signed area of a simple polygon (m², > 0 for counter-clockwise order).
double signed_area(const std::vector<Vec2>& poly);
double perimeter(const std::vector<Vec2>& poly);
Vec2 polygon_centroid(const std::vector<Vec2>& poly);

/// Returns the cell in counter-clockwise order, or throws InputError when the cell has fewer
/// than 3 vertices, repeated or collinear vertices, zero area, or is not convex. `what` names
/// the cell in the message (e.g. "mesh.msh: element 12").
std::vector<Vec2> checked_convex_cell(std::vector<Vec2> cell, const std::string& what);

/// Erodes a convex CCW polygon by r: the intersection of its edges' inner half-planes moved
/// inward by r. Edges that vanish (short Voronoi edges) drop out. Throws InputError naming
/// `what` when nothing of positive area is left (r too large for the cell).
std::vector<Vec2> erode(const std::vector<Vec2>& cell, double r, const std::string& what);

/// Exact area and second moment of core ⊕ disc(r), per unit thickness and density.
struct MassProperties {
    double area;         ///< A = A_core + P_core r + π r² (m²)
    Vec2 centroid;       ///< area centroid (m), in the frame of the given core vertices
    double polar_moment; ///< J = ∫ |x - centroid|² dA (m⁴); I = ρ t J (kg m²)
};

/// Decomposes the sphero-polygon into the core, one r-thick rectangle per edge and one
/// circular sector per vertex (opening = exterior angle) and sums their exact moments.
MassProperties sphero_polygon_mass(const std::vector<Vec2>& core, double r);

} // namespace thermodem::geometry
